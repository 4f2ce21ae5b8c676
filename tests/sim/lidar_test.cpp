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

double agreementOnMap(const std::string& relative_path, int poses, bool box2d) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/" + relative_path);
  const DistanceField field(map.grid);
  Config c;
  c.lidar.noise_stddev_m = 0.0;
  c.lidar.rate_hz = 1.0 / c.sim.dt_s;  // a scan every tick
  c.marbles.count = 0;
  c.lidar.box2d_ray_cast = box2d;
  c.lidar.caster_by_cost = false;  // the caster asked for, whatever the cost model says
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

// Box2D's world ray cast (the default) and the grid ray caster (exact traversal plus ray-sphere
// tests for marbles) give the same ranges, marbles included.
TEST(Lidar, GridRayCasterEqualsBox2dRayCast) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/smallworld.yaml");
  Config c;
  c.lidar.noise_stddev_m = 0.0;
  c.marbles.count = 8;
  c.lidar.box2d_ray_cast = false;
  Config box2d = c;
  box2d.lidar.box2d_ray_cast = true;
  box2d.lidar.caster_by_cost = false;  // Box2D whatever the cost model says
  Simulator grid_sim(map.grid, c, *map.start_pose), box2d_sim(map.grid, box2d, *map.start_pose);
  int beams = 0, equal = 0, marble_hits = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    const VelocityCommand command{0.6, 0.5 * std::sin(tick * 0.004)};
    const StepResult a = grid_sim.step(command), b = box2d_sim.step(command);
    ASSERT_EQ(a.scan.has_value(), b.scan.has_value());
    if (!a.scan) continue;
    for (std::size_t i = 0; i < a.scan->ranges.size(); ++i) {
      const double ra = a.scan->ranges[i], rb = b.scan->ranges[i];
      ++beams;
      // Box2D works in float: agree to 1 mm, or both without a return.
      if ((!std::isfinite(ra) && !std::isfinite(rb)) || std::abs(ra - rb) < 1e-3) ++equal;
    }
    // Count beams that end on a marble, so the test is known to exercise them.
    const Pose2 scanner = grid_sim.truePose().compose(a.scan->mount);
    for (std::size_t i = 0; i < a.scan->ranges.size(); ++i) {
      if (!std::isfinite(a.scan->ranges[i])) continue;
      const double angle = scanner.theta + a.scan->beamAngle(i);
      const Point2 end{scanner.x + a.scan->ranges[i] * std::cos(angle),
                       scanner.y + a.scan->ranges[i] * std::sin(angle)};
      for (const Marble& m : grid_sim.marbles())
        if (!m.collected && std::abs(distance(end, m.position) - c.marbles.radius_m) < 1e-3)
          ++marble_hits;
    }
  }
  EXPECT_GT(marble_hits, 100);
  EXPECT_GE(static_cast<double>(equal) / beams, 0.999) << equal << " of " << beams;
}

TEST(Lidar, AgreesWithARayMarchOnTheImage) {
  for (const std::string map :
       {"maps/bigworld.yaml", "maps/smallworld.yaml", "maps/fixtures/empty_box.yaml",
        "maps/fixtures/corridor.yaml", "maps/fixtures/l_room.yaml", "maps/fixtures/maze.yaml",
        "maps/fixtures/dead_end.yaml"}) {
    for (const bool box2d : {true, false}) {
      const double agreement = agreementOnMap(map, 40, box2d);
      EXPECT_GE(agreement, 0.99) << map;
      std::printf("%s (%s): %.4f of beams within one cell\n", map.c_str(), box2d ? "box2d" : "grid",
                  agreement);
    }
  }
}

}  // namespace
}  // namespace marblebot
