// Glass walls (issue #19): in the realistic profile with world.glass_walls, the map's glass
// stops the robot's body but the lidar sees through it, with both casters; in the clean
// profile (or with the key off) glass is an ordinary wall. Against hand-computed ranges on a
// room drawn here.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "marblebot/core/random.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

constexpr double kRes = 0.05;     // m per cell
constexpr double kGlassX = 4.0;   // the glass wall's west face (m)
constexpr double kOpaqueX = 7.0;  // the opaque wall's west face behind it (m)
constexpr double kRoomW = 10.0;   // room 10 x 5 m, origin (0, 0)
constexpr double kRoomH = 5.0;
const Pose2 kStart{2.0, 2.5, 0.0};  // facing the glass (east)

// A 10 x 5 m room with a one-cell border wall, a 0.1 m glass wall at x = 4.0 and a 0.1 m
// opaque wall at x = 7.0, both running from the south wall to the north wall.
struct GlassRoom {
  OccupancyGrid grid{
      static_cast<int>(kRoomW / kRes), static_cast<int>(kRoomH / kRes), kRes, {0.0, 0.0}};
  GlassMask glass{grid.cols(), grid.rows()};
  GlassRoom() {
    for (int row = 0; row < grid.rows(); ++row)
      for (int col = 0; col < grid.cols(); ++col) {
        const bool border =
            row == 0 || col == 0 || row == grid.rows() - 1 || col == grid.cols() - 1;
        const double x = (col + 0.5) * kRes;
        const bool in_glass = x > kGlassX && x < kGlassX + 0.1;
        const bool in_opaque = x > kOpaqueX && x < kOpaqueX + 0.1;
        if (border || in_glass || in_opaque) grid.set({col, row}, CellState::kOccupied);
        if (in_glass && !border) glass.setGlass({col, row});
      }
  }
};

// A lidar of 181 beams over 180 degrees (one per degree, beam 90 straight ahead), exact,
// a scan every tick; no marbles; the caster asked for.
Config lidarConfig(bool realistic, bool box2d) {
  Config c;
  c.lidar.beams = 181;
  c.lidar.fov_deg = 180.0;
  c.lidar.noise_stddev_m = 0.0;
  c.lidar.rate_hz = 1.0 / c.sim.dt_s;
  c.lidar.box2d_ray_cast = box2d;
  c.lidar.caster_by_cost = false;
  c.marbles.count = 0;
  c.world.profile = realistic ? "realistic" : "clean";
  c.world.lidar_dropout_probability = 0.0;
  c.world.lidar_short_return_probability = 0.0;
  c.world.lidar_mixed_pixel_probability = 0.0;
  return c;
}

LaserScan scanFrom(const GlassRoom& room, const Config& c, const Pose2& pose) {
  Simulator sim(room.grid, DistanceField(room.grid), c, pose, room.glass);
  const StepResult r = sim.step({0.0, 0.0});
  EXPECT_TRUE(r.scan.has_value());
  return r.scan.value_or(LaserScan{});
}

// Beams within 20 degrees of straight ahead meet the wall at x = wall_x (the scanner is
// mount_x_m ahead of the centre): range (wall_x - scanner x) / cos(angle), by hand.
void expectWallAhead(const LaserScan& scan, const Config& c, double wall_x,
                     const std::string& what) {
  const double scanner_x = kStart.x + c.lidar.mount_x_m;
  int checked = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double angle = scan.beamAngle(static_cast<int>(i));
    if (std::abs(angle) > degToRad(20.5)) continue;
    EXPECT_NEAR(scan.ranges[i], (wall_x - scanner_x) / std::cos(angle), 1e-3)
        << what << " beam " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 41) << what;
  EXPECT_NEAR(scan.ranges[90], wall_x - scanner_x, 1e-3) << what;  // straight ahead
}

TEST(Glass, LidarSeesThroughGlassToTheWallBehindWithBothCasters) {
  const GlassRoom room;
  for (bool box2d : {false, true}) {
    const Config c = lidarConfig(true, box2d);
    expectWallAhead(scanFrom(room, c, kStart), c, kOpaqueX,
                    box2d ? "realistic, Box2D" : "realistic, grid");
  }
}

TEST(Glass, CleanProfileAndTheKeyOffReadGlassAsAWall) {
  const GlassRoom room;
  for (bool box2d : {false, true}) {
    const Config clean = lidarConfig(false, box2d);
    expectWallAhead(scanFrom(room, clean, kStart), clean, kGlassX, "clean");
    Config off = lidarConfig(true, box2d);
    off.world.glass_walls = false;
    expectWallAhead(scanFrom(room, off, kStart), off, kGlassX, "glass_walls false");
  }
}

// The beams straight behind the glass, from the far side: the glass is just as invisible.
TEST(Glass, LidarSeesThroughGlassFromTheOtherSide) {
  const GlassRoom room;
  const Pose2 facing_west{6.0, 2.5, kPi};
  for (bool box2d : {false, true}) {
    const Config c = lidarConfig(true, box2d);
    const LaserScan scan = scanFrom(room, c, facing_west);
    const double scanner_x = facing_west.x - c.lidar.mount_x_m;
    // Straight ahead (west): through the glass to the border wall's east face at x = 0.05.
    EXPECT_NEAR(scan.ranges[90], scanner_x - kRes, 1e-3) << box2d;
  }
}

// Both casters agree beam by beam through glass at random poses and headings.
TEST(Glass, CastersAgreeThroughGlass) {
  const GlassRoom room;
  Config grid_config = lidarConfig(true, false);
  grid_config.lidar.beams = 200;
  grid_config.lidar.fov_deg = 270.0;
  Config box2d_config = grid_config;
  box2d_config.lidar.box2d_ray_cast = true;
  Simulator grid_sim(room.grid, DistanceField(room.grid), grid_config, kStart, room.glass);
  Simulator box2d_sim(room.grid, DistanceField(room.grid), box2d_config, kStart, room.glass);
  RandomStream random(5);
  int beams = 0, equal = 0, past_glass = 0;
  for (int k = 0; k < 200; ++k) {
    // Anywhere in the free space of the room at least 0.4 m from every wall.
    Pose2 pose;
    do {
      pose = {random.uniform(0.5, kRoomW - 0.5), random.uniform(0.5, kRoomH - 0.5),
              random.uniform(-kPi, kPi)};
    } while (std::abs(pose.x - kGlassX - 0.05) < 0.5 || std::abs(pose.x - kOpaqueX - 0.05) < 0.5);
    grid_sim.teleport(pose);
    box2d_sim.teleport(pose);
    const StepResult a = grid_sim.step({0.0, 0.0}), b = box2d_sim.step({0.0, 0.0});
    ASSERT_TRUE(a.scan && b.scan);
    const Pose2 scanner = grid_sim.truePose().compose(a.scan->mount);
    for (std::size_t i = 0; i < a.scan->ranges.size(); ++i) {
      const double ra = a.scan->ranges[i], rb = b.scan->ranges[i];
      ++beams;
      if ((!std::isfinite(ra) && !std::isfinite(rb)) || std::abs(ra - rb) < 1e-3) ++equal;
      // Count beams that crossed the glass, so the test is known to exercise it.
      const double end_x = scanner.x + ra * std::cos(scanner.theta + a.scan->beamAngle(i));
      if (std::isfinite(ra) && (scanner.x - kGlassX - 0.05) * (end_x - kGlassX - 0.05) < 0.0)
        ++past_glass;
    }
  }
  EXPECT_GE(static_cast<double>(equal) / beams, 0.999) << equal << " of " << beams;
  EXPECT_GT(past_glass, beams / 20);
}

// Driving into the glass: the body stops at its face, and that is a collision.
TEST(Glass, GlassStopsTheRobotAndCountsAsACollision) {
  const GlassRoom room;
  for (bool realistic : {true, false}) {
    const Config c = lidarConfig(realistic, false);
    Simulator sim(room.grid, DistanceField(room.grid), c, kStart, room.glass);
    for (int tick = 0; tick < static_cast<int>(8.0 / c.sim.dt_s); ++tick) sim.step({0.5, 0.0});
    EXPECT_LE(sim.truePose().x, kGlassX - c.robot.radius_m + 0.01) << realistic;
    EXPECT_GT(sim.truePose().x, kGlassX - c.robot.radius_m - 0.05) << realistic;
    EXPECT_EQ(sim.collisionCount(), 1) << realistic;
  }
}

// Only glass that is a wall of the world is seen through, and only in the realistic profile
// with the key on.
TEST(Glass, TransparentGlassIsTheMaskOnWallsOfTheWorld) {
  GlassRoom room;
  room.glass.setGlass({10, 10});  // a free cell: no wall to see through
  WorldConfig realistic;
  realistic.profile = "realistic";
  const GlassMask seen = transparentGlass(room.grid, room.glass, realistic);
  EXPECT_EQ(seen.glassCellCount(), room.glass.glassCellCount() - 1);
  EXPECT_FALSE(seen.isGlass({10, 10}));
  EXPECT_TRUE(transparentGlass(room.grid, room.glass, WorldConfig{}).empty());  // clean
  realistic.glass_walls = false;
  EXPECT_TRUE(transparentGlass(room.grid, room.glass, realistic).empty());
}

}  // namespace
}  // namespace marblebot
