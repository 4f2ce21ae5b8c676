#include "marblebot/sim/simulator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"

namespace marblebot {
namespace {

// A config with exact wheels and no sensor noise, so the truth can be predicted.
Config exactConfig() {
  Config c;
  c.odometry.wheel_radius_error_stddev = 0.0;
  c.odometry.track_width_error_stddev = 0.0;
  c.odometry.noise_per_sqrt_m = 0.0;
  c.lidar.noise_stddev_m = 0.0;
  c.marbles.count = 0;
  return c;
}

OccupancyGrid emptyHall(double width_m, double height_m) {
  const double res = 0.05;
  return OccupancyGrid(static_cast<int>(width_m / res), static_cast<int>(height_m / res), res,
                       {0.0, 0.0});
}

// Independent prediction of one wheel: the DC motor equations written out here
//   L di/dt = V - R i - Ke w,  J dw/dt = Kt i - b w,  dphi/dt = w
// solved exactly for piecewise-constant V with the matrix exponential of the augmented
// system [x; 1]. Returns the wheel angle (rad) after the phases.
struct Phase {
  double voltage;
  double duration_s;
};
double exactWheelAngle(const MotorConfig& m, const std::vector<Phase>& phases) {
  Eigen::Vector4d x(0, 0, 0, 1);  // i, w, phi, 1
  for (const Phase& p : phases) {
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a(0, 0) = -m.resistance_ohm / m.inductance_h;
    a(0, 1) = -m.back_emf_v_s_per_rad / m.inductance_h;
    a(0, 3) = p.voltage / m.inductance_h;
    a(1, 0) = m.torque_constant_nm_per_a / m.inertia_kg_m2;
    a(1, 1) = -m.viscous_friction_nm_s / m.inertia_kg_m2;
    a(2, 1) = 1.0;
    x = (a * p.duration_s).exp() * x;
  }
  return x(2);
}

// The voltage that holds a wheel at w in steady state: di/dt = dw/dt = 0 gives i = b w / Kt
// and V = R i + Ke w.
double holdingVoltage(const MotorConfig& m, double w) {
  return m.resistance_ohm * m.viscous_friction_nm_s * w / m.torque_constant_nm_per_a +
         m.back_emf_v_s_per_rad * w;
}

void drive(Simulator& sim, VelocityCommand command, int ticks) {
  for (int i = 0; i < ticks; ++i) sim.step(command);
}

TEST(Simulator, StraightTenMetreDriveEndsWhereTheMotorModelSays) {
  const Config c = exactConfig();
  const OccupancyGrid grid = emptyHall(30, 10);
  const Pose2 start{3.0, 5.0, 0.0};
  Simulator sim(grid, c, start);
  const int drive_ticks = 1000, coast_ticks = 400;  // 10 s at 1 m/s, then 4 s at rest
  drive(sim, {1.0, 0.0}, drive_ticks);
  drive(sim, {0.0, 0.0}, coast_ticks);

  const double w = 1.0 / c.robot.wheel_radius_m;
  const double phi = exactWheelAngle(
      c.motor,
      {{holdingVoltage(c.motor, w), drive_ticks * c.sim.dt_s}, {0.0, coast_ticks * c.sim.dt_s}});
  const double expected_distance = phi * c.robot.wheel_radius_m;
  ASSERT_NEAR(expected_distance, 10.0, 0.05);  // sanity of the prediction itself
  const Pose2 end = sim.truePose();
  EXPECT_NEAR(end.x - start.x, expected_distance, 0.002);
  EXPECT_NEAR(end.y, start.y, 1e-6);
  EXPECT_NEAR(end.theta, 0.0, 1e-9);
  EXPECT_EQ(sim.collisionCount(), 0);
}

TEST(Simulator, FullTurnOnTheSpotEndsWhereTheMotorModelSays) {
  const Config c = exactConfig();
  const OccupancyGrid grid = emptyHall(10, 10);
  const Pose2 start{5.0, 5.0, 0.3};
  Simulator sim(grid, c, start);
  const double turn_rate = 1.0;
  const int turn_ticks = static_cast<int>(std::lround(2 * kPi / turn_rate / c.sim.dt_s));
  const int settle_ticks = 400;
  drive(sim, {0.0, turn_rate}, turn_ticks);
  drive(sim, {0.0, 0.0}, settle_ticks);

  const double w = turn_rate * c.robot.track_width_m / 2 / c.robot.wheel_radius_m;
  const double phi = exactWheelAngle(
      c.motor,
      {{holdingVoltage(c.motor, w), turn_ticks * c.sim.dt_s}, {0.0, settle_ticks * c.sim.dt_s}});
  // Right wheel forward by phi, left wheel back by phi.
  const double expected_turn = 2 * phi * c.robot.wheel_radius_m / c.robot.track_width_m;
  ASSERT_NEAR(expected_turn, 2 * kPi, 0.05);
  const Pose2 end = sim.truePose();
  EXPECT_NEAR(angleDifference(end.theta, start.theta + expected_turn), 0.0, 1e-3);
  EXPECT_NEAR(end.x, start.x, 1e-6);
  EXPECT_NEAR(end.y, start.y, 1e-6);
}

TEST(Simulator, WallStopsTheRobotAtTopSpeedAndCountsOneCollision) {
  Config c = exactConfig();
  OccupancyGrid grid = emptyHall(20, 6);
  const int wall_col = static_cast<int>(12.0 / grid.resolution());
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = wall_col; col < wall_col + 4; ++col) grid.set({col, row}, CellState::kOccupied);
  Simulator sim(grid, c, {2.0, 3.0, 0.0});
  double max_x = 0.0;
  for (int i = 0; i < 1500; ++i) {  // 15 s at 1.2 m/s would be 18 m
    sim.step({c.robot.max_speed_m_s, 0.0});
    max_x = std::max(max_x, sim.truePose().x);
  }
  EXPECT_LE(max_x, 12.0 - c.robot.radius_m + 0.02);
  EXPECT_GE(max_x, 12.0 - c.robot.radius_m - 0.05);
  EXPECT_EQ(sim.collisionCount(), 1);
  ASSERT_EQ(sim.collisionPoints().size(), 1u);
}

TEST(Simulator, OdometryWithoutErrorsFollowsTheTruth) {
  const Config c = exactConfig();
  const OccupancyGrid grid = emptyHall(20, 20);
  const Pose2 start{10.0, 10.0, 0.5};
  Simulator sim(grid, c, start);
  StepResult last;
  for (int i = 0; i < 600; ++i) last = sim.step({0.6, 0.4 * std::sin(i * 0.01)});
  const Pose2 odometry_in_world = start.compose(last.odometry.pose);
  EXPECT_NEAR(odometry_in_world.x, sim.truePose().x, 1e-6);
  EXPECT_NEAR(odometry_in_world.y, sim.truePose().y, 1e-6);
  EXPECT_NEAR(angleDifference(odometry_in_world.theta, sim.truePose().theta), 0.0, 1e-9);
}

TEST(Simulator, OdometryWithErrorsDrifts) {
  Config c;  // default errors
  c.marbles.count = 0;
  const OccupancyGrid grid = emptyHall(30, 30);
  const Pose2 start{15.0, 15.0, 0.0};
  Simulator sim(grid, c, start);
  StepResult last;
  for (int i = 0; i < 6000; ++i) last = sim.step({0.5, 0.25});  // circles for 60 s
  const Pose2 odometry_in_world = start.compose(last.odometry.pose);
  EXPECT_GT(distance(odometry_in_world, sim.truePose()), 0.01);
}

TEST(Simulator, MarblesKeepClearOfWallsAndEachOther) {
  Config c = exactConfig();
  c.marbles.count = 25;
  const OccupancyGrid grid = emptyHall(20, 15);
  const DistanceField field(grid);
  Simulator sim(grid, c, {10.0, 7.5, 0.0});
  ASSERT_EQ(sim.marbles().size(), 25u);
  const double half_cell_diagonal = grid.resolution() * std::sqrt(0.5);
  for (const Marble& a : sim.marbles()) {
    EXPECT_GE(field.atWorld(a.position),
              c.marbles.radius_m + c.marbles.wall_clearance_m - half_cell_diagonal - 1e-9);
    for (const Marble& b : sim.marbles())
      if (a.id < b.id) {
        EXPECT_GE(distance(a.position, b.position),
                  2 * c.marbles.radius_m + c.marbles.min_spacing_m);
      }
  }
}

TEST(Simulator, SameSeedSameWorldDifferentSeedDifferentMarbles) {
  Config c;
  c.marbles.count = 10;
  const OccupancyGrid grid = emptyHall(20, 15);
  Simulator a(grid, c, {10, 7.5, 0}), b(grid, c, {10, 7.5, 0});
  c.sim.seed = 2;
  Simulator other(grid, c, {10, 7.5, 0});
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(a.marbles()[i].position.x, b.marbles()[i].position.x);
    EXPECT_EQ(a.marbles()[i].position.y, b.marbles()[i].position.y);
  }
  EXPECT_NE(a.marbles()[0].position.x, other.marbles()[0].position.x);
  for (int i = 0; i < 500; ++i) {
    const StepResult ra = a.step({0.7, 0.3}), rb = b.step({0.7, 0.3});
    ASSERT_EQ(ra.odometry.pose.x, rb.odometry.pose.x);
    ASSERT_EQ(ra.scan.has_value(), rb.scan.has_value());
    if (ra.scan) {
      ASSERT_EQ(ra.scan->ranges, rb.scan->ranges);
    }
  }
  EXPECT_EQ(a.truePose().x, b.truePose().x);
}

TEST(Simulator, TouchingAMarbleCollectsItWithoutACollision) {
  Config c = exactConfig();
  c.marbles.count = 1;
  c.lidar.rate_hz = 100.0;
  const OccupancyGrid grid = emptyHall(12, 12);
  Simulator sim(grid, c, {6.0, 6.0, 0.0});
  const Point2 m = sim.marbles()[0].position;
  // Stand 3 m from the marble, facing it, then drive at it.
  const double heading = std::atan2(m.y - 6.0, m.x - 6.0);
  const Pose2 before{m.x - 3.0 * std::cos(heading), m.y - 3.0 * std::sin(heading), heading};
  ASSERT_GT(DistanceField(grid).atWorld({before.x, before.y}), c.robot.radius_m);
  sim.teleport(before);
  const StepResult first = sim.step({0.0, 0.0});
  ASSERT_TRUE(first.scan);
  const std::size_t centre_beam = first.scan->ranges.size() / 2;
  EXPECT_NEAR(first.scan->ranges[centre_beam], 3.0 - c.lidar.mount_x_m - c.marbles.radius_m, 0.01);
  bool collected = false;
  for (int i = 0; i < 600 && !collected; ++i)
    collected = !sim.step({0.8, 0.0}).collected_marbles.empty();
  EXPECT_TRUE(collected);
  EXPECT_TRUE(sim.marbles()[0].collected);
  EXPECT_EQ(sim.collisionCount(), 0);
  // Gone from the sensors: the centre beam now reaches past where the marble was.
  const StepResult after = sim.step({0.0, 0.0});
  ASSERT_TRUE(after.scan);
  const Pose2 p = sim.truePose();
  const double to_marble_far_side = distance(Point2{p.x, p.y}, m) + c.marbles.radius_m;
  EXPECT_GT(after.scan->ranges[centre_beam], to_marble_far_side);
}

TEST(Simulator, TooManyMarblesIsBadInput) {
  Config c;
  c.marbles.count = 500;
  const OccupancyGrid grid = emptyHall(8, 8);
  EXPECT_THROW(Simulator(grid, c, {4, 4, 0}), InputError);
}

}  // namespace
}  // namespace marblebot
