// How the io loaders write a field path and a value into an error message
// (docs/formats.md, "Errors"). Private to mrmp_io.
#pragma once

#include <cstddef>
#include <sstream>
#include <string>

namespace mrmp::io::field_text {

// A key or a string as it appears in a message: quoted, and cut short.
inline std::string shown(const std::string& s) {
  constexpr size_t kShown = 64;
  return "'" + (s.size() <= kShown ? s : s.substr(0, kShown) + "...") + "'";
}

// A number as it appears in a message (the stream's default format).
inline std::string shown_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// "path.key", or "key" at the top.
inline std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// "path[i]".
inline std::string index_path(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

}  // namespace mrmp::io::field_text
