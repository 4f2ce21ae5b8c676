// The doorways of a map (see doorways.h).
#include "marblebot/map/doorways.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace marblebot {
namespace {

// Door geometry (m): the gap's width, the thickest wall, how far the wall must run on past each
// end of the gap and the free space needed on both sides of it.
constexpr double kDoorMinWidthM = 0.6;
constexpr double kDoorMaxWidthM = 1.4;
constexpr double kDoorMaxWallThicknessM = 0.5;
constexpr double kDoorWallRunM = 0.3;
constexpr double kDoorFreeDepthM = 1.0;

int cellsFor(double metres, double resolution) {
  return std::max(1, static_cast<int>(std::lround(metres / resolution)));
}

// Cells of the grid seen along one of the two axes: (u, v) is (col, row) for gaps along a row
// and (row, col) for gaps along a column.
struct AxisView {
  const OccupancyGrid& grid;
  bool along_rows;
  int uSize() const { return along_rows ? grid.cols() : grid.rows(); }
  int vSize() const { return along_rows ? grid.rows() : grid.cols(); }
  CellIndex cell(int u, int v) const { return along_rows ? CellIndex{u, v} : CellIndex{v, u}; }
  bool free(int u, int v) const { return grid.isFree(cell(u, v)); }
  bool wall(int u, int v) const {
    const CellIndex c = cell(u, v);
    return grid.contains(c) && grid.at(c) == CellState::kOccupied;
  }
};

// Non-free cells of the wall at (u, v) across the axis (v - k .. v + k), with (u, v) itself.
int wallThicknessAcross(const AxisView& g, int u, int v, int limit) {
  int thickness = 1;
  for (int k = 1; k <= limit && g.wall(u, v - k); ++k) ++thickness;
  for (int k = 1; k <= limit && g.wall(u, v + k); ++k) ++thickness;
  return thickness;
}

bool freeRunAcross(const AxisView& g, int u, int v, int step, int cells) {
  for (int k = 1; k <= cells; ++k)
    if (!g.free(u, v + step * k)) return false;
  return true;
}

bool wallRunsOn(const AxisView& g, int u, int v, int step, int cells) {
  for (int k = 0; k < cells; ++k)
    if (!g.wall(u + step * k, v)) return false;
  return true;
}

// One gap of a door: cells u0..u1 of line v.
struct Gap {
  int u0, u1, v;
};

// The gaps of doors along every line of one axis.
std::vector<Gap> doorGaps(const AxisView& g) {
  const double res = g.grid.resolution();
  const int min_w = cellsFor(kDoorMinWidthM, res), max_w = cellsFor(kDoorMaxWidthM, res);
  const int max_thick = cellsFor(kDoorMaxWallThicknessM, res);
  const int run_on = cellsFor(kDoorWallRunM, res), depth = cellsFor(kDoorFreeDepthM, res);
  std::vector<Gap> gaps;
  for (int v = 0; v < g.vSize(); ++v) {
    int u = 0;
    while (u < g.uSize()) {
      if (!g.free(u, v)) {
        ++u;
        continue;
      }
      const int u0 = u;
      while (u < g.uSize() && g.free(u, v)) ++u;
      const int u1 = u - 1, width = u1 - u0 + 1;
      if (width < min_w || width > max_w || !g.wall(u0 - 1, v) || !g.wall(u1 + 1, v)) continue;
      if (!wallRunsOn(g, u0 - 1, v, -1, run_on) || !wallRunsOn(g, u1 + 1, v, +1, run_on)) continue;
      if (wallThicknessAcross(g, u0 - 1, v, max_thick) > max_thick ||
          wallThicknessAcross(g, u1 + 1, v, max_thick) > max_thick)
        continue;
      const int middle = (u0 + u1) / 2;
      if (!freeRunAcross(g, middle, v, -1, depth) || !freeRunAcross(g, middle, v, +1, depth))
        continue;
      gaps.push_back({u0, u1, v});
    }
  }
  return gaps;
}

// A door: the gaps of consecutive lines through one wall.
struct Door {
  bool along_rows;
  std::vector<Gap> gaps;
};

std::vector<Door> groupGaps(const std::vector<Gap>& gaps, bool along_rows) {
  std::vector<Door> doors;
  for (const Gap& gap : gaps) {
    bool joined = false;
    for (Door& d : doors) {
      const Gap& last = d.gaps.back();
      if (last.v + 1 == gap.v && gap.u0 <= last.u1 && gap.u1 >= last.u0) {
        d.gaps.push_back(gap);
        joined = true;
        break;
      }
    }
    if (!joined) doors.push_back({along_rows, {gap}});
  }
  return doors;
}

std::vector<Door> gapGroups(const OccupancyGrid& map) {
  std::vector<Door> doors = groupGaps(doorGaps({map, true}), true);
  const std::vector<Door> across = groupGaps(doorGaps({map, false}), false);
  doors.insert(doors.end(), across.begin(), across.end());
  return doors;
}

Doorway toDoorway(const OccupancyGrid& map, const Door& door) {
  const AxisView view{map, door.along_rows};
  const Gap& g = door.gaps[door.gaps.size() / 2];
  Doorway out{map.cellCentre(view.cell(g.u0, g.v)), map.cellCentre(view.cell(g.u1, g.v)), {}};
  for (const Gap& gap : door.gaps)
    for (int u = gap.u0; u <= gap.u1; ++u) out.cells.push_back(view.cell(u, gap.v));
  return out;
}

}  // namespace

std::vector<Doorway> findDoorways(const OccupancyGrid& map) {
  std::vector<Doorway> doorways;
  for (const Door& d : gapGroups(map)) doorways.push_back(toDoorway(map, d));
  return doorways;
}

}  // namespace marblebot
