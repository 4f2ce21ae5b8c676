// Lidar ranges (Box2D ray casts against the merged wall boxes) against an independent ray
// march on the map image itself.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

// Walks the beam in 2 mm steps until it is in a cell that is not free or leaves the grid.
double marchOnImage(const OccupancyGrid& grid, Point2 from, double angle, double max_range) {
  const double step = 0.002;
  for (double d = 0.0; d <= max_range; d += step) {
    const CellIndex c =
        grid.worldToCell({from.x + d * std::cos(angle), from.y + d * std::sin(angle)});
    if (!grid.isFree(c)) return d;
  }
  return std::numeric_limits<double>::infinity();
}

double agreementOnMap(const std::string& relative_path, int poses) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/" + relative_path);
  const DistanceField field(map.grid);
  Config c;
  c.lidar.noise_stddev_m = 0.0;
  c.lidar.rate_hz = 1.0 / c.sim.dt_s;  // a scan every tick
  c.marbles.count = 0;
  RandomStream random(17);
  Simulator sim(map.grid, c, *map.start_pose);
  int agree = 0, total = 0;
  for (int k = 0; k < poses; ++k) {
    Pose2 pose;
    do {
      pose = {map.grid.origin().x + random.uniform01() * map.grid.widthMetres(),
              map.grid.origin().y + random.uniform01() * map.grid.heightMetres(),
              random.uniform(-kPi, kPi)};
    } while (field.atWorld({pose.x, pose.y}) < c.robot.radius_m + 0.05);
    sim.teleport(pose);
    const StepResult r = sim.step({0.0, 0.0});
    EXPECT_TRUE(r.scan.has_value());
    if (!r.scan) continue;
    const Pose2 scanner = sim.truePose().compose(r.scan->mount);
    for (std::size_t i = 0; i < r.scan->ranges.size(); ++i) {
      const double expected =
          marchOnImage(map.grid, {scanner.x, scanner.y}, scanner.theta + r.scan->beamAngle(i),
                       c.lidar.range_max_m);
      const double got = r.scan->ranges[i];
      const bool both_none = !std::isfinite(expected) && !std::isfinite(got);
      const bool close = std::isfinite(expected) && std::isfinite(got) &&
                         std::abs(expected - got) <= map.grid.resolution();
      // A wall just beyond the maximum range may be seen by one and not the other.
      const bool at_range_limit =
          std::abs(std::min(expected, got) - c.lidar.range_max_m) < map.grid.resolution();
      agree += (both_none || close || at_range_limit) ? 1 : 0;
      ++total;
    }
  }
  return static_cast<double>(agree) / total;
}

TEST(Lidar, AgreesWithARayMarchOnTheImage) {
  for (const std::string map :
       {"maps/bigworld.yaml", "maps/smallworld.yaml", "maps/fixtures/empty_box.yaml",
        "maps/fixtures/corridor.yaml", "maps/fixtures/l_room.yaml", "maps/fixtures/maze.yaml",
        "maps/fixtures/dead_end.yaml"}) {
    const double agreement = agreementOnMap(map, 40);
    EXPECT_GE(agreement, 0.99) << map;
    std::printf("%s: %.4f of beams within one cell\n", map.c_str(), agreement);
  }
}

}  // namespace
}  // namespace marblebot
