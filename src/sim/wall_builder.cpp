#include "wall_builder.h"

#include <map>
#include <utility>

namespace marblebot::sim {
namespace {

using Run = std::pair<int, int>;  // [col_begin, col_end)

std::vector<Run> blockedRuns(const OccupancyGrid& grid, int row) {
  std::vector<Run> runs;
  int col = 0;
  while (col < grid.cols()) {
    if (grid.isFree({col, row})) {
      ++col;
      continue;
    }
    const int begin = col;
    while (col < grid.cols() && !grid.isFree({col, row})) ++col;
    runs.emplace_back(begin, col);
  }
  return runs;
}

}  // namespace

std::vector<CellRect> mergeBlockedCells(const OccupancyGrid& grid) {
  std::vector<CellRect> done;
  std::map<Run, CellRect> open;  // rectangles still growing downwards, keyed by their run
  for (int row = 0; row < grid.rows(); ++row) {
    std::map<Run, CellRect> next;
    for (const Run& run : blockedRuns(grid, row)) {
      auto it = open.find(run);
      if (it != open.end()) {
        it->second.row_end = row + 1;
        next.emplace(run, it->second);
        open.erase(it);
      } else {
        next.emplace(run, CellRect{run.first, row, run.second, row + 1});
      }
    }
    for (const auto& [run, rect] : open) done.push_back(rect);
    open = std::move(next);
  }
  for (const auto& [run, rect] : open) done.push_back(rect);
  return done;
}

}  // namespace marblebot::sim
