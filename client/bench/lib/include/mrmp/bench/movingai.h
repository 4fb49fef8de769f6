// Reads the MovingAI benchmark formats: grid maps (.map) and MAPF scenarios
// (.scen, version 1). Strict: anything unexpected is an error that names the
// file and line.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mrmp/bench/grid_mapf.h"

namespace mrmp::io {

class MovingAiError : public std::runtime_error {
 public:
  MovingAiError(std::string file, int line, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based, 0 when the file as a whole is at fault
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string problem_;
};

// One scenario row: start and goal as (x = column, y = row).
struct ScenRow {
  int line = 0;  // in the scen file
  int bucket = 0;
  std::string map;  // the map file named by the row
  int map_width = 0;
  int map_height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  double optimal_length = 0;  // 8-connected, as the file gives it
};

// `.map`: "type octile", "height H", "width W", "map", then H rows of W
// cells. '.', 'G' and 'S' are free; '@', 'O', 'T' and 'W' are obstacles.
GridMap load_movingai_map(const std::string& path);
GridMap parse_movingai_map(const std::string& text, const std::string& source);

// `.scen`: "version 1" then one row per line (9 tab- or space-separated fields).
std::vector<ScenRow> load_movingai_scen(const std::string& path);
std::vector<ScenRow> parse_movingai_scen(const std::string& text, const std::string& source);

// The first `agents` rows as a MAPF problem on `map`: checks the rows' map
// size, bounds, free cells and distinct starts and goals, naming the scen
// file `source` and the row's line.
MapfProblem mapf_problem(const GridMap& map, const std::vector<ScenRow>& rows, size_t agents,
                         const std::string& source);

}  // namespace mrmp::io
