#include "mrmp/bench/movingai.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace mrmp::io {

namespace {

std::string describe(const std::string& file, int line, const std::string& problem) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": " << problem;
  return s.str();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MovingAiError(path, 0, "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Lines without their ending ("\n" or "\r\n").
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      if (!cur.empty() && cur.back() == '\r') cur.pop_back();
      lines.push_back(std::move(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) {
    if (cur.back() == '\r') cur.pop_back();
    lines.push_back(std::move(cur));
  }
  return lines;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream s(line);
  std::string f;
  while (s >> f) out.push_back(f);
  return out;
}

bool blank(const std::string& line) {
  return fields(line).empty();
}

bool parse_int(const std::string& s, long* out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_double(const std::string& s, double* out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

// "name N" with 1 <= N <= limit.
int header_int(const std::vector<std::string>& lines, size_t i, const char* name,
               const std::string& source, long limit) {
  if (i >= lines.size()) {
    throw MovingAiError(source, static_cast<int>(i) + 1,
                        std::string("expected '") + name + " N', got end of file");
  }
  const auto f = fields(lines[i]);
  long v = 0;
  if (f.size() != 2 || f[0] != name || !parse_int(f[1], &v)) {
    throw MovingAiError(source, static_cast<int>(i) + 1,
                        std::string("expected '") + name + " N', got '" + lines[i] + "'");
  }
  if (v < 1 || v > limit) {
    throw MovingAiError(
        source, static_cast<int>(i) + 1,
        std::string(name) + " must be in 1.." + std::to_string(limit) + ", got " + f[1]);
  }
  return static_cast<int>(v);
}

}  // namespace

MovingAiError::MovingAiError(std::string file, int line, std::string problem)
    : std::runtime_error(describe(file, line, problem)),
      file_(std::move(file)),
      line_(line),
      problem_(std::move(problem)) {}

GridMap parse_movingai_map(const std::string& text, const std::string& source) {
  const std::vector<std::string> lines = split_lines(text);
  if (lines.empty()) throw MovingAiError(source, 0, "empty file");
  const auto type = fields(lines[0]);
  if (type.size() != 2 || type[0] != "type") {
    throw MovingAiError(source, 1, "expected 'type octile', got '" + lines[0] + "'");
  }
  if (type[1] != "octile") {
    throw MovingAiError(source, 1, "unsupported map type '" + type[1] + "' (expected octile)");
  }
  constexpr long kMaxSide = 1 << 14;
  GridMap m;
  m.height = header_int(lines, 1, "height", source, kMaxSide);
  m.width = header_int(lines, 2, "width", source, kMaxSide);
  if (lines.size() < 4 || fields(lines[3]) != std::vector<std::string>{"map"}) {
    throw MovingAiError(source, 4,
                        "expected 'map', got " +
                            (lines.size() < 4 ? std::string("end of file") : "'" + lines[3] + "'"));
  }
  m.blocked.assign(static_cast<size_t>(m.width) * static_cast<size_t>(m.height), 0);
  for (int y = 0; y < m.height; ++y) {
    const size_t li = 4 + static_cast<size_t>(y);
    const int line_no = static_cast<int>(li) + 1;
    if (li >= lines.size()) {
      throw MovingAiError(
          source, line_no,
          "expected " + std::to_string(m.height) + " map rows, got " + std::to_string(y));
    }
    const std::string& row = lines[li];
    if (static_cast<int>(row.size()) != m.width) {
      throw MovingAiError(source, line_no,
                          "map row " + std::to_string(y) + " has " + std::to_string(row.size()) +
                              " cells, expected " + std::to_string(m.width));
    }
    for (int x = 0; x < m.width; ++x) {
      const char c = row[static_cast<size_t>(x)];
      uint8_t b = 0;
      switch (c) {
        case '.':
        case 'G':
        case 'S':
          b = 0;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          b = 1;
          break;
        default:
          throw MovingAiError(
              source, line_no,
              "unknown cell '" + std::string(1, c) + "' at column " + std::to_string(x + 1));
      }
      m.blocked[static_cast<size_t>(m.cell(x, y))] = b;
    }
  }
  for (size_t li = 4 + static_cast<size_t>(m.height); li < lines.size(); ++li) {
    if (!blank(lines[li])) {
      throw MovingAiError(source, static_cast<int>(li) + 1, "text after the last map row");
    }
  }
  return m;
}

GridMap load_movingai_map(const std::string& path) {
  return parse_movingai_map(read_file(path), path);
}

std::vector<ScenRow> parse_movingai_scen(const std::string& text, const std::string& source) {
  const std::vector<std::string> lines = split_lines(text);
  if (lines.empty()) throw MovingAiError(source, 0, "empty file");
  const auto version = fields(lines[0]);
  double v = 0;
  if (version.size() != 2 || version[0] != "version" || !parse_double(version[1], &v)) {
    throw MovingAiError(source, 1, "expected 'version 1', got '" + lines[0] + "'");
  }
  if (v != 1.0) throw MovingAiError(source, 1, "unsupported scen version " + version[1]);
  std::vector<ScenRow> rows;
  for (size_t li = 1; li < lines.size(); ++li) {
    const int line_no = static_cast<int>(li) + 1;
    const auto f = fields(lines[li]);
    if (f.empty()) continue;
    if (f.size() != 9) {
      throw MovingAiError(source, line_no,
                          "expected 9 fields (bucket map width height start_x start_y goal_x "
                          "goal_y optimal_length), got " +
                              std::to_string(f.size()));
    }
    static const char* const kNames[] = {"bucket",  "map",    "width",  "height",        "start_x",
                                         "start_y", "goal_x", "goal_y", "optimal_length"};
    long ints[8] = {};
    for (size_t k : {0u, 2u, 3u, 4u, 5u, 6u, 7u}) {
      if (!parse_int(f[k], &ints[k]) || ints[k] < 0 || ints[k] > (1 << 20)) {
        throw MovingAiError(
            source, line_no,
            std::string(kNames[k]) + ": expected a non-negative integer, got '" + f[k] + "'");
      }
    }
    ScenRow r;
    r.line = line_no;
    r.bucket = static_cast<int>(ints[0]);
    r.map = f[1];
    r.map_width = static_cast<int>(ints[2]);
    r.map_height = static_cast<int>(ints[3]);
    r.start_x = static_cast<int>(ints[4]);
    r.start_y = static_cast<int>(ints[5]);
    r.goal_x = static_cast<int>(ints[6]);
    r.goal_y = static_cast<int>(ints[7]);
    if (!parse_double(f[8], &r.optimal_length) || r.optimal_length < 0) {
      throw MovingAiError(source, line_no,
                          "optimal_length: expected a non-negative number, got '" + f[8] + "'");
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<ScenRow> load_movingai_scen(const std::string& path) {
  return parse_movingai_scen(read_file(path), path);
}

MapfProblem mapf_problem(const GridMap& map, const std::vector<ScenRow>& rows, size_t agents,
                         const std::string& source) {
  if (agents > rows.size()) {
    throw MovingAiError(source, 0,
                        "asked for " + std::to_string(agents) + " agents, the file has " +
                            std::to_string(rows.size()) + " rows");
  }
  MapfProblem p;
  p.map = &map;
  std::set<int> starts, goals;
  for (size_t i = 0; i < agents; ++i) {
    const ScenRow& r = rows[i];
    if (r.map_width != map.width || r.map_height != map.height) {
      throw MovingAiError(source, r.line,
                          "row is for a " + std::to_string(r.map_width) + "x" +
                              std::to_string(r.map_height) + " map, the map is " +
                              std::to_string(map.width) + "x" + std::to_string(map.height));
    }
    auto cell = [&](int x, int y, const char* what) {
      if (!map.in_bounds(x, y)) {
        throw MovingAiError(source, r.line,
                            std::string(what) + " (" + std::to_string(x) + "," + std::to_string(y) +
                                ") is outside the map");
      }
      const int c = map.cell(x, y);
      if (!map.free(c)) {
        throw MovingAiError(source, r.line,
                            std::string(what) + " (" + std::to_string(x) + "," + std::to_string(y) +
                                ") is an obstacle");
      }
      return c;
    };
    const int s = cell(r.start_x, r.start_y, "start");
    const int g = cell(r.goal_x, r.goal_y, "goal");
    if (!starts.insert(s).second) {
      throw MovingAiError(source, r.line, "start is another agent's start");
    }
    if (!goals.insert(g).second)
      throw MovingAiError(source, r.line, "goal is another agent's goal");
    p.starts.push_back(s);
    p.goals.push_back(g);
  }
  return p;
}

}  // namespace mrmp::io
