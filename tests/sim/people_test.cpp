// People of the realistic world (issue #19): placement, walking, pausing, determinism, the
// lidar's view of them and the attribution of their contacts with the robot. Truth is computed
// here independently: the map's distance field, hand-computed ranges, distances over sim time.
#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/map/distance_field.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

constexpr double kRes = 0.05;

// Exact wheels, no noise, no marbles, no lidar faults: the realistic profile with people only.
Config peopleConfig(int people = 3) {
  Config c;
  c.odometry.wheel_radius_error_stddev = 0.0;
  c.odometry.track_width_error_stddev = 0.0;
  c.odometry.noise_per_sqrt_m = 0.0;
  c.lidar.noise_stddev_m = 0.0;
  c.marbles.count = 0;
  c.world.profile = "realistic";
  c.world.people = people;
  c.world.lidar_dropout_probability = 0.0;
  c.world.lidar_short_return_probability = 0.0;
  c.world.lidar_mixed_pixel_probability = 0.0;
  return c;
}

OccupancyGrid hall(double width_m, double height_m) {
  return OccupancyGrid(static_cast<int>(std::lround(width_m / kRes)),
                       static_cast<int>(std::lround(height_m / kRes)), kRes, {0.0, 0.0});
}

// Marks the world rectangle [x0, x1] x [y0, y1] (m) occupied.
void wall(OccupancyGrid& grid, double x0, double y0, double x1, double y1) {
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const Point2 c = grid.cellCentre({col, row});
      if (c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1)
        grid.set({col, row}, CellState::kOccupied);
    }
}

// Two rooms joined by a 1.2 m door, and a closed 3 x 3 m box room nobody can reach.
OccupancyGrid twoRoomsAndAClosedBox() {
  OccupancyGrid grid = hall(20, 10);
  wall(grid, 9.9, 0.0, 10.1, 4.4);   // the dividing wall, below the door
  wall(grid, 9.9, 5.6, 10.1, 10.0);  // and above it
  wall(grid, 14.0, 6.0, 18.0, 6.2);  // the closed box: 4 x 3.2 m outside, walls 0.2 m
  wall(grid, 14.0, 9.0, 18.0, 9.2);
  wall(grid, 14.0, 6.0, 14.2, 9.2);
  wall(grid, 17.8, 6.0, 18.0, 9.2);
  return grid;
}

void idle(Simulator& sim, int ticks) {
  for (int i = 0; i < ticks; ++i) sim.step({0.0, 0.0});
}

TEST(People, CleanProfileHasNone) {
  Config c = peopleConfig();
  c.world.profile = "clean";
  Simulator sim(hall(10, 10), c, {2.0, 2.0, 0.0});
  idle(sim, 100);
  EXPECT_TRUE(sim.people().empty());
  EXPECT_EQ(sim.personContactCount(), 0);
}

TEST(People, StartAwayFromTheRobotAndStayInReachableFreeSpaceWithTheirClearance) {
  Config c = peopleConfig(4);
  c.marbles.count = 3;  // people walk around marbles too
  const OccupancyGrid grid = twoRoomsAndAClosedBox();
  const DistanceField field(grid);
  const Pose2 start{2.0, 5.0, 0.0};
  Simulator sim(grid, c, start);
  ASSERT_EQ(sim.people().size(), 4u);
  for (const Person& p : sim.people())
    EXPECT_GE(distance(p.position, Point2{start.x, start.y}), 2.0);
  // 120 s of sim time: everyone keeps radius + 5 cm from every wall and marble and stays out of
  // the box.
  bool someone_crossed_the_door = false;
  double least_clearance = 1e9;
  for (int tick = 0; tick < 12000; ++tick) {
    sim.step({0.0, 0.0});
    for (const Person& p : sim.people()) {
      least_clearance = std::min(least_clearance, field.atWorld(p.position) - p.radius_m);
      for (const Marble& m : sim.marbles())
        least_clearance = std::min(
            least_clearance, distance(m.position, p.position) - c.marbles.radius_m - p.radius_m);
      const bool in_box =
          p.position.x > 14.0 && p.position.x < 18.0 && p.position.y > 6.0 && p.position.y < 9.2;
      ASSERT_FALSE(in_box) << "t " << sim.time() << " at " << p.position.x << "," << p.position.y;
      if (p.position.x > 10.5) someone_crossed_the_door = true;
    }
  }
  EXPECT_GE(least_clearance, 0.05);
  EXPECT_TRUE(someone_crossed_the_door);  // they do walk between the rooms
}

TEST(People, WalkAtTheConfiguredSpeedThenPause) {
  Config c = peopleConfig(1);
  c.world.person_speed_m_s = 0.8;
  c.world.person_pause_s = 1.5;
  Simulator sim(hall(20, 10), c, {1.0, 1.0, 0.0});
  const Point2 a{5.0, 5.0}, b{9.0, 8.0};  // 5 m apart
  sim.routePerson(0, {a, b});
  // Walking: 0.8 m/s * 0.01 s per tick, straight towards b, until the 5 m are done.
  const double dt = c.sim.dt_s;
  int walked_ticks = 0;
  while (distance(sim.people()[0].position, b) > 1e-9 && walked_ticks < 10000) {
    const Point2 before = sim.people()[0].position;
    sim.step({0.0, 0.0});
    const Point2 now = sim.people()[0].position;
    if (distance(now, b) > 1e-9) {
      ASSERT_NEAR(distance(before, now), 0.8 * dt, 1e-9);
      ASSERT_FALSE(sim.people()[0].standing);
    }
    ++walked_ticks;
  }
  EXPECT_NEAR(walked_ticks * dt, 5.0 / 0.8, dt);
  // Standing at b for the pause, then walking on.
  int standing_ticks = 0;
  while (distance(sim.people()[0].position, b) < 1e-9 && standing_ticks < 10000) {
    sim.step({0.0, 0.0});
    ++standing_ticks;
  }
  EXPECT_NEAR(standing_ticks * dt, 1.5, 2 * dt);
  const double first_step = distance(sim.people()[0].position, b);  // towards the next place
  EXPECT_GT(first_step, 0.0);
  EXPECT_LE(first_step, 0.8 * dt + 1e-9);
}

std::vector<Point2> trajectory(std::uint64_t seed) {
  Config c = peopleConfig(3);
  c.sim.seed = seed;
  Simulator sim(twoRoomsAndAClosedBox(), c, {2.0, 5.0, 0.0});
  std::vector<Point2> points;
  for (int tick = 0; tick < 6000; ++tick) {
    sim.step({0.0, 0.0});
    if (tick % 50 == 0)
      for (const Person& p : sim.people()) points.push_back(p.position);
  }
  return points;
}

TEST(People, SameSeedSameWalks) {
  const std::vector<Point2> a = trajectory(7), b = trajectory(7), other = trajectory(8);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x);
    ASSERT_EQ(a[i].y, b[i].y);
  }
  double moved = 0.0;  // the walks are not trivially equal: people move, and seeds differ
  for (std::size_t i = 3; i < a.size(); ++i) moved += distance(a[i], a[i - 3]);
  EXPECT_GT(moved, 10.0);
  bool differs = false;
  for (std::size_t i = 0; i < std::min(a.size(), other.size()); ++i)
    differs = differs || distance(a[i], other[i]) > 0.1;
  EXPECT_TRUE(differs);
}

// The beam nearest heading 0 meets a person standing 3 m ahead of the scanner on that beam:
// range 3 - radius. Both casters.
void expectLidarSeesPerson(bool box2d) {
  Config c = peopleConfig(1);
  c.lidar.box2d_ray_cast = box2d;
  c.lidar.caster_by_cost = false;
  const Pose2 start{3.0, 5.0, 0.0};
  Simulator sim(hall(10, 10), c, start);
  LaserScan geometry = *sim.step({0.0, 0.0}).scan;
  std::size_t beam = 0;
  for (std::size_t i = 0; i < geometry.ranges.size(); ++i)
    if (std::abs(geometry.beamAngle(i)) < std::abs(geometry.beamAngle(beam))) beam = i;
  const Pose2 scanner = sim.truePose().compose(geometry.mount);
  const double angle = scanner.theta + geometry.beamAngle(beam);
  const Point2 person{scanner.x + 3.0 * std::cos(angle), scanner.y + 3.0 * std::sin(angle)};
  sim.routePerson(0, {person});
  std::optional<LaserScan> scan;
  for (int i = 0; i < 200 && !scan; ++i) scan = sim.step({0.0, 0.0}).scan;
  ASSERT_TRUE(scan);
  EXPECT_NEAR(scan->ranges[beam], 3.0 - c.world.person_radius_m, 1e-5);
  // Beams that pass the person read the far wall at x = 10.
  const std::size_t beside = beam + 10;  // about 0.2 rad off: 0.6 m off the person at 3 m
  const double a = scanner.theta + scan->beamAngle(beside);
  EXPECT_NEAR(scan->ranges[beside], (10.0 - scanner.x) / std::cos(a), 1e-3);
  // Without the person (sent away), the beam reads the wall too.
  sim.routePerson(0, {{8.0, 1.0}});
  scan.reset();
  for (int i = 0; i < 200 && !scan; ++i) scan = sim.step({0.0, 0.0}).scan;
  ASSERT_TRUE(scan);
  EXPECT_NEAR(scan->ranges[beam], (10.0 - scanner.x) / std::cos(angle), 1e-3);
}
TEST(People, LidarSeesAPersonGridCaster) {
  expectLidarSeesPerson(false);
}
TEST(People, LidarSeesAPersonBox2dCaster) {
  expectLidarSeesPerson(true);
}

TEST(People, PersonWalkingIntoAStoppedRobotIsAContactNotACollision) {
  const Config c = peopleConfig(1);
  Simulator sim(hall(20, 10), c, {5.0, 5.0, 0.0});
  sim.routePerson(0, {{9.0, 5.0}, {1.0, 5.0}}, /*yields=*/false);
  idle(sim, 500);  // 5 s at 1 m/s: it reaches the robot after 3.5 m
  EXPECT_GE(sim.personContactCount(), 1);
  EXPECT_EQ(sim.collisionCount(), 0);
  EXPECT_EQ(sim.personCollisionCount(), 0);
  EXPECT_LT(sim.truePose().x, 4.9);  // it pushed the robot on its way
}

TEST(People, PolitePersonStandsBeforeAStoppedRobot) {
  const Config c = peopleConfig(1);
  const Pose2 robot{5.0, 5.0, 0.0};
  Simulator sim(hall(20, 10), c, robot);
  sim.routePerson(0, {{9.0, 5.0}, {1.0, 5.0}});
  double closest = 1e9;
  for (int tick = 0; tick < 450; ++tick) {  // < the 5 s patience
    sim.step({0.0, 0.0});
    closest = std::min(closest, sim.people()[0].position.x - robot.x);
  }
  const double contact = c.world.person_radius_m + c.robot.radius_m;
  EXPECT_GT(closest, contact + 0.5);  // it stopped about 0.6 m short
  EXPECT_LT(closest, contact + 0.7);
  EXPECT_TRUE(sim.people()[0].standing);
  EXPECT_EQ(sim.personContactCount(), 0);
  EXPECT_EQ(sim.collisionCount(), 0);
}

// A place right beside the robot: the path ends past where the yield test looks, and the person
// used to walk on into the robot and shove it (its body is kinematic). It stops short.
TEST(People, APolitePersonNeverWalksIntoTheRobot) {
  const Config c = peopleConfig(1);
  const Pose2 robot{5.0, 5.0, 0.0};
  Simulator sim(hall(20, 10), c, robot);
  const double contact = c.world.person_radius_m + c.robot.radius_m;
  sim.routePerson(0, {{robot.x, robot.y + 3.0}, {robot.x, robot.y + contact - 0.1}});
  double closest = 1e9;
  for (int tick = 0; tick < 400; ++tick) {  // 4 s: under the patience
    sim.step({0.0, 0.0});
    closest = std::min(closest, distance(sim.people()[0].position, Point2{robot.x, robot.y}));
  }
  EXPECT_GE(closest, contact);
  EXPECT_EQ(sim.personContactCount(), 0);
  EXPECT_NEAR(sim.truePose().y, robot.y, 1e-9);  // not pushed
}

// A corridor 1.3 m wide (walls 0.15 m thick) and 20 m long; the robot stops in its middle, where
// a person (radius 0.25, clearance 0.35 from the walls) cannot pass it. A person sent past it
// stands the patience (5 s), then walks elsewhere on its own side; standing again before the
// robot each time one of its new places lay beyond it is what it must not do.
TEST(People, APersonTheRobotBlocksInACorridorWalksElsewhereOnItsOwnSide) {
  const Config c = peopleConfig(1);
  OccupancyGrid corridor = hall(20.0, 1.6);
  wall(corridor, 0.0, 0.0, 20.0, 0.15);
  wall(corridor, 0.0, 1.45, 20.0, 1.6);
  const Pose2 robot{10.0, 0.8, 0.0};
  Simulator sim(corridor, c, robot);
  sim.routePerson(0, {{14.0, 0.8}, {2.0, 0.8}});
  const double near = c.robot.radius_m + c.world.person_radius_m + 0.6 + 0.1;  // standing gap
  double near_s = 0.0, farthest_x = 0.0;
  for (int tick = 0; tick < 60 * 100; ++tick) {  // 60 s
    sim.step({0.0, 0.0});
    const Point2 p = sim.people()[0].position;
    if (distance(p, Point2{robot.x, robot.y}) < near) near_s += c.sim.dt_s;
    farthest_x = std::max(farthest_x, p.x);
    ASSERT_GT(p.x, robot.x);  // never past the robot
  }
  EXPECT_GE(near_s, 5.0);        // the patience, once
  EXPECT_LT(near_s, 5.0 + 1.0);  // and not again
  EXPECT_GT(farthest_x, 14.0);   // it walked away along its side
  EXPECT_EQ(sim.personContactCount(), 0);
}

// A person who stands for the robot right beside it (inside the disc new paths keep out of) walks
// away once its patience is over; it used to find no path out and stand there for good.
TEST(People, APersonStandingBesideTheRobotWalksAwayFromIt) {
  const Config c = peopleConfig(1);
  const Pose2 robot{10.0, 5.0, 0.0};
  Simulator sim(hall(20.0, 10.0), c, robot);
  const double beside = c.robot.radius_m + c.world.person_radius_m + 0.05;  // 5 cm apart
  sim.routePerson(0, {{robot.x + beside, robot.y}, {2.0, robot.y}});        // through the robot
  double farthest = 0.0, nearest = 1e9;
  for (int tick = 0; tick < 30 * 100; ++tick) {  // 30 s
    sim.step({0.0, 0.0});
    const double d = distance(sim.people()[0].position, Point2{robot.x, robot.y});
    farthest = std::max(farthest, d);
    nearest = std::min(nearest, d);
  }
  EXPECT_GT(farthest, 3.0);           // it left
  EXPECT_GE(nearest, beside - 1e-9);  // never nearer the robot than it stood
  EXPECT_EQ(sim.personContactCount(), 0);
}

TEST(People, RobotDrivingIntoAStandingPersonIsACollision) {
  const Config c = peopleConfig(1);
  Simulator sim(hall(20, 10), c, {3.0, 5.0, 0.0});
  sim.routePerson(0, {{6.0, 5.0}});
  for (int tick = 0; tick < 800; ++tick) sim.step({0.5, 0.0});
  EXPECT_EQ(sim.collisionCount(), 1);
  EXPECT_EQ(sim.personCollisionCount(), 1);
  EXPECT_EQ(sim.personContactCount(), 0);
  ASSERT_EQ(sim.collisionPoints().size(), 1u);
  EXPECT_NEAR(sim.collisionPoints()[0].x, 6.0 - c.world.person_radius_m - c.robot.radius_m, 0.05);
  EXPECT_NEAR(sim.people()[0].position.x, 6.0, 1e-12);  // a person is not pushed
}

}  // namespace
}  // namespace marblebot
