#include "mrmp/core/identifier.h"

namespace mrmp {

namespace {

bool allowed(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

// A printable, bounded rendering of untrusted text for a message.
std::string quoted(std::string_view v) {
  std::string out = "'";
  for (size_t i = 0; i < v.size() && i < kMaxIdentifierLength; ++i) {
    const auto c = static_cast<unsigned char>(v[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (v.size() > kMaxIdentifierLength) out += "...";
  return out + "'";
}

}  // namespace

bool is_identifier(std::string_view id) {
  if (id.empty() || id.size() > kMaxIdentifierLength || id.front() == '.') return false;
  for (char c : id) {
    if (!allowed(c)) return false;
  }
  return true;
}

std::optional<std::string> identifier_problem(std::string_view what, std::string_view value,
                                              bool optional) {
  if (optional && value.empty()) return std::nullopt;
  if (is_identifier(value)) return std::nullopt;
  return std::string(what) + " " + quoted(value) + " is not a valid identifier (" +
         kIdentifierRule + ")";
}

}  // namespace mrmp
