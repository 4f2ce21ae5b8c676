#include "marblebot/map/raster.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "marblebot/core/error.h"

namespace marblebot {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One axis of the Amanatides & Woo traversal. The ray length at each cell line is computed
/// from the start, not accumulated, so it stays exact to rounding on long rays.
class AxisTraversal {
 public:
  /// `position`: start in continuous cell units; `rate`: signed cells crossed per metre of ray;
  /// `cell`: the integer cell containing the start.
  AxisTraversal(double position, double rate, int cell)
      : position_(position), rate_(rate), cell_(cell) {}

  /// Ray length (m) at which the ray crosses the next cell line (infinite if parallel).
  double nextCrossingM() const {
    if (rate_ == 0.0) return kInfinity;
    const int line = rate_ > 0.0 ? cell_ + 1 : cell_;
    return (line - position_) / rate_;
  }
  /// Moves to the neighbouring cell across that line; returns the new cell index.
  int advance() {
    cell_ += rate_ > 0.0 ? 1 : -1;
    return cell_;
  }

 private:
  double position_;
  double rate_;
  int cell_;
};

}  // namespace

std::optional<double> castRayOnGrid(const OccupancyGrid& grid, Point2 from, double angle_rad,
                                    double max_range_m) {
  MB_ASSERT(std::isfinite(from.x) && std::isfinite(from.y) && std::isfinite(angle_rad),
            "ray start and angle must be finite");
  MB_ASSERT(max_range_m >= 0.0, "ray max range must be >= 0");

  double col = 0.0, row = 0.0;
  grid.worldToContinuous(from, col, row);
  CellIndex cell = grid.worldToCell(from);
  if (!grid.isFree(cell)) return 0.0;  // starting in a wall, unknown, or outside the grid

  // Cells per metre of ray: world +y is decreasing row.
  AxisTraversal along_col(col, std::cos(angle_rad) / grid.resolution(), cell.col);
  AxisTraversal along_row(row, -std::sin(angle_rad) / grid.resolution(), cell.row);

  // Each step crosses the nearer cell line; the ray length there is where it enters the next
  // cell. The grid is finite and at least one rate is non-zero, so the loop ends at the border.
  while (true) {
    const double col_crossing_m = along_col.nextCrossingM();
    const double row_crossing_m = along_row.nextCrossingM();
    double entry_m = 0.0;
    if (col_crossing_m <= row_crossing_m) {
      entry_m = col_crossing_m;
      cell.col = along_col.advance();
    } else {
      entry_m = row_crossing_m;
      cell.row = along_row.advance();
    }
    if (entry_m > max_range_m) return std::nullopt;
    if (!grid.isFree(cell)) return std::max(entry_m, 0.0);
  }
}

double segmentClearanceBound(const OccupancyGrid& grid, const DistanceField& field, Point2 a,
                             Point2 b, double stop_below_m) {
  if (!grid.contains(grid.worldToCell(a)) || !grid.contains(grid.worldToCell(b))) return 0.0;
  const double length = distance(a, b);
  CellIndex cell = grid.worldToCell(a);
  double col = 0.0, row = 0.0;
  grid.worldToContinuous(a, col, row);
  const double ux = length > 0.0 ? (b.x - a.x) / length : 0.0;
  const double uy = length > 0.0 ? (b.y - a.y) / length : 0.0;
  AxisTraversal along_col(col, ux / grid.resolution(), cell.col);
  AxisTraversal along_row(row, -uy / grid.resolution(), cell.row);
  // The part of the segment in the current cell runs from `enter_m` to the next crossing.
  auto pointAt = [&](double t) { return Point2{a.x + ux * t, a.y + uy * t}; };
  double bound = kInfinity, enter_m = 0.0;
  while (true) {
    const double exit_m = std::min({along_col.nextCrossingM(), along_row.nextCrossingM(), length});
    const Point2 centre = grid.cellCentre(cell);
    const double reach =
        std::max(distance(pointAt(enter_m), centre), distance(pointAt(exit_m), centre));
    bound = std::min(bound, field.at(cell) - reach);
    if (bound < stop_below_m || exit_m >= length) return bound;
    if (along_col.nextCrossingM() <= along_row.nextCrossingM())
      cell.col = along_col.advance();
    else
      cell.row = along_row.advance();
    enter_m = exit_m;
  }
}

FreeRegions findFreeRegions(const OccupancyGrid& grid, const DistanceField& field,
                            double min_clearance_m) {
  MB_ASSERT(field.cols() == grid.cols() && field.rows() == grid.rows(),
            "distance field and grid sizes differ");
  const int cols = grid.cols(), rows = grid.rows();
  FreeRegions regions;
  regions.label.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), -1);
  const auto index = [cols](CellIndex c) { return static_cast<std::size_t>(c.row) * cols + c.col; };
  const auto eligible = [&](CellIndex c) {
    return grid.isFree(c) && field.at(c) >= min_clearance_m && regions.label[index(c)] < 0;
  };

  // Breadth-first flood fill from each unlabelled eligible cell in row-major order, so labels
  // are numbered in the order of each region's top-left-most cell (deterministic).
  std::deque<CellIndex> frontier;
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if (!eligible({col, row})) continue;
      const int label = regions.count++;
      int size = 0;
      regions.label[index({col, row})] = label;
      frontier.push_back({col, row});
      while (!frontier.empty()) {
        const CellIndex c = frontier.front();
        frontier.pop_front();
        ++size;
        for (const CellIndex n : {CellIndex{c.col + 1, c.row}, CellIndex{c.col - 1, c.row},
                                  CellIndex{c.col, c.row + 1}, CellIndex{c.col, c.row - 1}}) {
          if (!eligible(n)) continue;
          regions.label[index(n)] = label;
          frontier.push_back(n);
        }
      }
      regions.size.push_back(size);
      // Strictly larger only: on a tie the region found first (lowest label) stays largest.
      if (regions.largest < 0 || size > regions.size[regions.largest]) regions.largest = label;
    }
  }
  return regions;
}

std::optional<Pose2> defaultStartPose(const OccupancyGrid& grid, const DistanceField& field,
                                      double robot_radius_m) {
  const FreeRegions regions = findFreeRegions(grid, field, robot_radius_m);
  if (regions.largest < 0) return std::nullopt;

  // Row-major scan with a strict comparison: ties go to the smallest row, then col.
  std::optional<CellIndex> best;
  double best_clearance_m = -1.0;
  for (int row = 0; row < grid.rows(); ++row) {
    for (int col = 0; col < grid.cols(); ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * grid.cols() + col;
      if (regions.label[i] != regions.largest) continue;
      const double clearance_m = field.at({col, row});
      if (clearance_m > best_clearance_m) {
        best_clearance_m = clearance_m;
        best = CellIndex{col, row};
      }
    }
  }
  MB_ASSERT(best.has_value(), "the largest free region has no cells");
  const Point2 centre = grid.cellCentre(*best);
  return Pose2{centre.x, centre.y, 0.0};
}

}  // namespace marblebot
