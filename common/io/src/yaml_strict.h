// The strict first pass over a YAML document, on yaml-cpp's event stream,
// before any node tree is built (docs/formats.md, "Strict YAML"). Private
// to mrmp_io.
#pragma once

#include <yaml-cpp/mark.h>

#include <string>

namespace mrmp::io::yaml_strict {

// A mark's line, 1-based; 0 when the mark has none.
inline int line_of(const YAML::Mark& m) {
  return m.line >= 0 ? m.line + 1 : 0;
}

// Refuses, as a ScenarioError with the field and the line, what the node API
// cannot see or would take too long to build: text that is not UTF-8 or has
// a NUL byte, a key given twice in one mapping, a key that is not a plain
// scalar, nesting deeper than kMaxYamlDepth, lists past the format's caps,
// more than kMaxYamlNodes nodes with every alias expanded, an alias inside
// the node it names, a quoted string never closed, and a second document.
void strict_pass(const std::string& text, const std::string& source);

}  // namespace mrmp::io::yaml_strict
