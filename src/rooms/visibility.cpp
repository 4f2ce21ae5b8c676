#include "marblebot/rooms/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace marblebot {

VisibilityMap::VisibilityMap(const OccupancyGrid& grid, double range_m)
    : grid_(grid),
      range_m_(range_m),
      ray_count_(std::max(
          16, static_cast<int>(std::ceil(2.0 * kPi * range_m / (0.5 * grid.resolution()))))),
      count_(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0),
      stamp_(count_.size(), 0) {}

std::vector<std::uint32_t> VisibilityMap::visibleFrom(Point2 p) {
  std::vector<std::uint32_t> cells;
  ++query_;
  const CellIndex c = grid_.worldToCell(p);
  if (!grid_.isFree(c)) return cells;
  for (int i = 0; i < ray_count_; ++i) castRay(p, 2.0 * kPi * i / ray_count_, range_m_, cells);
  return cells;
}

std::vector<std::uint32_t> VisibilityMap::visibleInFan(
    Point2 p, double heading_rad, double half_angle_rad,
    const std::function<double(double angle_rad)>& ray_range_m) {
  std::vector<std::uint32_t> cells;
  ++query_;
  if (!grid_.isFree(grid_.worldToCell(p))) return cells;
  const double width = 2.0 * std::clamp(half_angle_rad, 0.0, kPi);
  const int rays = 1 + static_cast<int>(std::ceil(ray_count_ * width / (2.0 * kPi)));
  for (int i = 0; i <= rays; ++i) {
    const double angle = heading_rad - 0.5 * width + width * i / rays;
    castRay(p, angle, ray_range_m ? std::min(range_m_, ray_range_m(angle)) : range_m_, cells);
  }
  return cells;
}

void VisibilityMap::add(const std::vector<std::uint32_t>& cells) {
  for (std::uint32_t i : cells)
    if (count_[i] < 65535) ++count_[i];
}

void VisibilityMap::remove(const std::vector<std::uint32_t>& cells) {
  for (std::uint32_t i : cells)
    if (count_[i] > 0) --count_[i];
}

void VisibilityMap::castRay(Point2 from, double angle_rad, double range_m,
                            std::vector<std::uint32_t>& out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double col = 0, row = 0;
  grid_.worldToContinuous(from, col, row);
  CellIndex cell = grid_.worldToCell(from);
  const double res = grid_.resolution();
  const double dc = std::cos(angle_rad) / res, dr = -std::sin(angle_rad) / res;  // cells per m
  const int step_c = dc > 0 ? 1 : -1, step_r = dr > 0 ? 1 : -1;
  // Ray length (m) at the next column / row line.
  double next_c = dc == 0 ? kInf : ((dc > 0 ? cell.col + 1 : cell.col) - col) / dc;
  double next_r = dr == 0 ? kInf : ((dr > 0 ? cell.row + 1 : cell.row) - row) / dr;
  const double delta_c = dc == 0 ? kInf : std::abs(1.0 / dc);
  const double delta_r = dr == 0 ? kInf : std::abs(1.0 / dr);
  const int cols = grid_.cols();
  double travelled = 0.0;
  while (true) {
    const std::uint32_t index = static_cast<std::uint32_t>(cell.row) * cols + cell.col;
    if (stamp_[index] != query_) stamp_[index] = query_, out.push_back(index);
    if (next_c < next_r) {
      travelled = next_c;
      next_c += delta_c;
      cell.col += step_c;
    } else {
      travelled = next_r;
      next_r += delta_r;
      cell.row += step_r;
    }
    if (travelled > range_m || !grid_.isFree(cell)) return;
    // A cell entered within range counts only if its centre is within range too.
    const double dx = (cell.col + 0.5 - col) * res, dy = (cell.row + 0.5 - row) * res;
    if (dx * dx + dy * dy > range_m * range_m) return;
  }
}

}  // namespace marblebot
