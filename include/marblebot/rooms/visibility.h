#pragma once
// Which free grid cells the robot sees when it turns on the spot at a set of viewpoints: a fan
// of rays from each viewpoint, each traversed cell by cell (Amanatides & Woo, 1987) up to the
// range or the first cell that is not free. Rays are spaced so that neighbouring rays are at
// most half a cell apart at full range, so every cell in view is crossed by a ray. A cell
// counts as in range when its centre is within range_m of the viewpoint. The rooms place their
// nodes with it; the mission (issue #18) asks it what one camera frame saw, a fan of rays.
#include <cstdint>
#include <functional>
#include <vector>

#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

class VisibilityMap {
 public:
  VisibilityMap(const OccupancyGrid& grid, double range_m);
  /// Row-major indices of the free cells seen from `p` (world m), each once.
  std::vector<std::uint32_t> visibleFrom(Point2 p);
  /// The same within the fan of half-width half_angle_rad about heading_rad (world frame, rad,
  /// counter-clockwise), with the rays as dense as visibleFrom's. ray_range_m, if given, gives
  /// each ray's range (m, at most the map's) from its angle: something not in the map (a
  /// marble) that stops it sooner.
  std::vector<std::uint32_t> visibleInFan(
      Point2 p, double heading_rad, double half_angle_rad,
      const std::function<double(double angle_rad)>& ray_range_m = nullptr);
  /// Adds / removes a viewpoint's cells (as returned by visibleFrom) to the view counts.
  void add(const std::vector<std::uint32_t>& cells);
  void remove(const std::vector<std::uint32_t>& cells);
  void addViewpoint(Point2 p) { add(visibleFrom(p)); }
  bool seen(std::size_t index) const { return count_[index] != 0; }
  int viewers(std::size_t index) const { return count_[index]; }

 private:
  void castRay(Point2 from, double angle_rad, double range_m, std::vector<std::uint32_t>& out);
  const OccupancyGrid& grid_;
  double range_m_;
  int ray_count_;
  std::vector<std::uint16_t> count_;
  std::vector<std::uint32_t> stamp_;  ///< last query that listed the cell, to list it once
  std::uint32_t query_ = 0;
};

}  // namespace marblebot
