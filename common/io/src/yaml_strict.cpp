#include "yaml_strict.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

#include "field_text.h"
#include "mrmp/io/file_access.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::io::yaml_strict {

namespace {

using field_text::index_path;
using field_text::join_path;
using field_text::shown;

// The first pass over a document, on yaml-cpp's event stream, before any node
// tree is built: what the node API cannot see or would take too long to
// build. Refuses, with the field and the line, a key given twice in one
// mapping (yaml-cpp keeps both pairs), a key that is not a plain scalar (a
// sequence, a mapping, an alias or null), nesting deeper than
// kMaxYamlDepth, more entries than the caps of the lists the format has
// (obstacles, robot models, agents, the joints of a chain), more than
// kMaxYamlNodes nodes with every alias expanded (a few lines of nested
// aliases otherwise stand for billions of nodes), an alias inside the node
// it names (a cycle), and a second document in the file.
class StrictPass : public YAML::EventHandler {
 public:
  StrictPass(std::string file, const std::string& text) : file_(std::move(file)), text_(text) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    // A second document ("---") would be ignored by YAML::Load: refuse it.
    if (++documents_ > 1)
      fail(mark, "", "a second YAML document (after '---'); a file holds one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    leaf(mark, nullptr, "null", anchor, 1);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchor_nodes_.find(anchor);
    if (it == anchor_nodes_.end()) {
      std::string path;
      begin(mark, nullptr, "an alias", &path);
      fail(mark, path, "an alias inside the node it names (a cycle)");
    }
    leaf(mark, nullptr, "an alias", 0, it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    closed_quote(mark);
    leaf(mark, &value, "a scalar", anchor, 1);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, false, anchor);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, true, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    std::string path;
    size_t entries = 0;       // list items, or keys of a mapping
    bool value_next = false;  // a mapping: the next node is the value of `key`
    std::string key;
    std::map<std::string, int> keys;  // key -> 1-based line where first seen
    size_t cap = 0;                   // 0: none
    const char* what = nullptr;       // what the cap counts
    YAML::anchor_t anchor = 0;        // 0: none
    size_t nodes = 1;                 // in this subtree, aliases expanded
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& field,
                         const std::string& problem) const {
    throw ScenarioError(file_, line_of(mark), field.empty() ? "(document)" : field, problem);
  }

  // yaml-cpp takes a quoted scalar that is never closed as running to the
  // end of the document, the rest of the file as its text: refused.
  void closed_quote(const YAML::Mark& mark) const {
    if (mark.pos < 0) return;
    // yaml-cpp counts positions after a UTF-8 byte order mark.
    const size_t bom = text_.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
    const size_t at = static_cast<size_t>(mark.pos) + bom;
    if (at >= text_.size() || (text_[at] != '"' && text_[at] != '\'')) return;
    const char quote = text_[at];
    for (size_t i = at + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;  // an escape: the next character is not the end
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' is a quote inside a single-quoted string
        } else {
          return;
        }
      }
    }
    fail(mark, "",
         "YAML syntax error: a quoted string is not closed (it would run to the end of the "
         "file)");
  }

  // The caps of the lists the format has, by field path.
  static void set_cap(Frame* f, const std::vector<Frame>& stack) {
    if (!f->map && f->path == "workspace.obstacles") {
      f->cap = kMaxObstacles;
      f->what = "obstacles";
    } else if (!f->map && f->path == "agents") {
      f->cap = kMaxAgents;
      f->what = "agents";
    } else if (f->map && f->path == "robot_models") {
      f->cap = kMaxRobotModels;
      f->what = "robot models";
    } else if (!f->map && stack.size() == 3 && stack[1].path == "robot_models" &&
               f->path == join_path(stack[2].path, "joints")) {
      f->cap = kMaxChainJoints;
      f->what = "joints";
    }
  }

  // A node begins: as a key of the mapping on top (`key` is its text, or
  // null when it is not a plain scalar), or as a value. Returns the path of a
  // value, or nothing for a key.
  bool begin(const YAML::Mark& mark, const std::string* key, const char* kind, std::string* path) {
    if (stack_.empty()) {
      *path = "";
      return true;
    }
    Frame& top = stack_.back();
    if (top.map && !top.value_next) {
      if (!key) {
        fail(mark, top.path,
             std::string("a key must be a plain scalar, not ") + kind +
                 " (complex keys are not part of the format)");
      }
      const int line = line_of(mark);
      auto [it, fresh] = top.keys.emplace(*key, line);
      if (!fresh) {
        fail(
            mark, join_path(top.path, *key),
            "duplicate key " + shown(*key) + " (first at line " + std::to_string(it->second) + ")");
      }
      count(mark, &top);
      top.key = *key;
      top.value_next = true;
      return false;
    }
    if (top.map) {
      top.value_next = false;
      *path = join_path(top.path, top.key);
    } else {
      *path = index_path(top.path, top.entries);
      count(mark, &top);
    }
    return true;
  }

  void count(const YAML::Mark& mark, Frame* f) const {
    ++f->entries;
    if (f->cap && f->entries > f->cap) {
      fail(mark, f->path,
           "more than " + std::to_string(f->cap) + " " + f->what + " (the cap is " +
               std::to_string(f->cap) + ")");
    }
  }

  // `nodes` more nodes in the document, aliases expanded. Every subtree is
  // part of the document, so no count exceeds the cap: none wraps.
  void add_nodes(const YAML::Mark& mark, const std::string& path, size_t nodes) {
    if (nodes > kMaxYamlNodes - nodes_) {
      fail(mark, path,
           "the document has more than " + std::to_string(kMaxYamlNodes) +
               " nodes with its aliases expanded (the cap)");
    }
    nodes_ += nodes;
  }

  void leaf(const YAML::Mark& mark, const std::string* value, const char* kind,
            YAML::anchor_t anchor, size_t nodes) {
    std::string path;
    begin(mark, value, kind, &path);
    add_nodes(mark, path, nodes);
    if (!stack_.empty()) stack_.back().nodes += nodes;
    if (anchor) anchor_nodes_[anchor] = nodes;
  }

  void close() {
    const Frame& f = stack_.back();
    if (f.anchor) anchor_nodes_[f.anchor] = f.nodes;
    const size_t nodes = f.nodes;
    stack_.pop_back();
    if (!stack_.empty()) stack_.back().nodes += nodes;
  }

  void open(const YAML::Mark& mark, bool map, YAML::anchor_t anchor) {
    // The depth first: unbalanced brackets ("[[[[...") reach yaml-cpp as
    // flow keys, which would otherwise be reported as complex keys.
    if (stack_.size() >= kMaxYamlDepth) {
      fail(mark, stack_.back().path,
           "nested more than " + std::to_string(kMaxYamlDepth) +
               " levels deep (the format needs far fewer)");
    }
    std::string path;
    begin(mark, nullptr, map ? "a mapping" : "a sequence", &path);
    add_nodes(mark, path, 1);
    Frame f;
    f.map = map;
    f.path = path;
    f.anchor = anchor;
    set_cap(&f, stack_);
    stack_.push_back(std::move(f));
  }

  std::string file_;
  const std::string& text_;
  std::vector<Frame> stack_;
  int documents_ = 0;
  size_t nodes_ = 0;                               // so far, aliases expanded
  std::map<YAML::anchor_t, size_t> anchor_nodes_;  // closed anchors: their subtree's nodes
};

// The text as UTF-8, and no NUL byte: yaml-cpp passes invalid bytes through
// into names and ids (which then broke JSON output), and reads a NUL as the
// end of a scalar. An overlong form, a surrogate or a code point past
// U+10FFFF is invalid too. Refused with the line.
void check_utf8(const std::string& text, const std::string& source) {
  int line = 1;
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    if (c == '\n') ++line;
    if (c == 0) throw ScenarioError(source, line, "(document)", "a NUL byte in the text");
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    uint32_t cp = 0;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
      cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      cp = c & 0x07u;
    }
    bool ok = len > 0 && i + len <= n;
    for (size_t k = 1; ok && k < len; ++k) {
      ok = (p[i + k] & 0xC0u) == 0x80u;
      cp = (cp << 6) | (p[i + k] & 0x3Fu);
    }
    if (ok && len == 3) ok = cp >= 0x800 && (cp < 0xD800 || cp > 0xDFFF);
    if (ok && len == 4) ok = cp >= 0x10000 && cp <= 0x10FFFF;
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw ScenarioError(
          source, line, "(document)",
          std::string("invalid UTF-8 (byte ") + hex + "); a document is UTF-8 text");
    }
    i += len;
  }
}

}  // namespace

void strict_pass(const std::string& text, const std::string& source) {
  check_utf8(text, source);
  std::istringstream in(text);
  YAML::Parser parser(in);
  StrictPass pass(source, text);
  while (parser.HandleNextDocument(pass)) {
  }
}

}  // namespace mrmp::io::yaml_strict
