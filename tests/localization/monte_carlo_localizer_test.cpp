// The filter end to end. Ground truth comes from the simulator (maze fixture, lidar cast
// against the Box2D walls, noisy odometry) or from the map module's grid ray caster; the
// filter never sees it.
#include "marblebot/localization/monte_carlo_localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "marblebot/mission/wander.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

LoadedMap maze() {
  return loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/fixtures/maze.yaml");
}

Config testConfig(std::uint64_t seed) {
  Config config;
  config.sim.seed = seed;
  config.marbles.count = 2;
  return config;
}

struct DriveResult {
  double max_error_after_s = 0.0;  ///< largest position error after `settle_s`
  double final_error = 0.0;
  double final_heading_error = 0.0;
  bool all_finite = true;
};

// Drives the wander behaviour for `seconds`, feeding the filter; errors against the truth.
DriveResult drive(Simulator& sim, MonteCarloLocalizer& filter, const Config& config, double seconds,
                  double settle_s) {
  ReactiveWander wander(config.wander, config.robot, RandomStream(config.sim.seed, "behaviour"));
  VelocityCommand command{};
  DriveResult r;
  const int ticks = static_cast<int>(seconds / config.sim.dt_s);
  for (int i = 0; i < ticks; ++i) {
    const StepResult step = sim.step(command);
    filter.addOdometry(step.odometry);
    if (step.scan) {
      filter.addScan(*step.scan);
      command = wander.decide(*step.scan);
    }
    const Pose2 estimate = filter.estimate();
    r.all_finite = r.all_finite && estimate.isFinite();
    const double error = distance(estimate, sim.truePose());
    if (step.time_s >= settle_s) r.max_error_after_s = std::max(r.max_error_after_s, error);
    r.final_error = error;
    r.final_heading_error = std::abs(angleDifference(estimate.theta, sim.truePose().theta));
  }
  return r;
}

TEST(MonteCarloLocalizer, TracksFromAKnownPoseWhileOdometryDrifts) {
  const LoadedMap map = maze();
  const Config config = testConfig(3);
  const Pose2 start = *map.start_pose;
  Simulator sim(map.grid, config, start);
  MonteCarloLocalizer filter(map.grid, config.localization, 3);
  filter.initialiseAt(start, diagonalCovariance(0.1, 0.1, 0.05));
  const DriveResult r = drive(sim, filter, config, 120.0, 5.0);
  EXPECT_TRUE(r.all_finite);
  EXPECT_LT(r.max_error_after_s, 0.25);
  EXPECT_LT(r.final_error, 0.1);
  EXPECT_LT(r.final_heading_error, degToRad(3.0));
  EXPECT_EQ(filter.status(), LocalizerStatus::kTracking);
  // KLD-sampling: a converged filter runs at (or near) its lower bound.
  EXPECT_LE(filter.summary().particles_min,
            static_cast<std::size_t>(config.localization.min_particles * 2));
  EXPECT_GT(filter.summary().updates, 50u);
}

TEST(MonteCarloLocalizer, LocalizesGloballyFromAUniformStart) {
  const LoadedMap map = maze();
  int converged = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    Config config = testConfig(seed);
    config.localization.global_candidates = 100000;
    config.localization.max_particles = 5000;
    Simulator sim(map.grid, config, *map.start_pose);
    MonteCarloLocalizer filter(map.grid, config.localization, seed);
    filter.initialiseGlobal();
    const DriveResult r = drive(sim, filter, config, 40.0, 40.0);
    EXPECT_TRUE(r.all_finite);
    if (r.final_error < 0.25 && r.final_heading_error < degToRad(10.0)) ++converged;
  }
  EXPECT_EQ(converged, 3);
}

// Kidnapped: teleported to the free place farthest away, the filter must notice the poor fit,
// search globally and be back within 0.25 m of the truth after 60 s of driving.
TEST(MonteCarloLocalizer, RecoversAfterKidnapping) {
  const LoadedMap map = maze();
  int recovered = 0;
  for (std::uint64_t seed : {5, 6, 7, 8}) {
    Config config = testConfig(seed);
    config.localization.max_particles = 5000;
    Simulator sim(map.grid, config, *map.start_pose);
    MonteCarloLocalizer filter(map.grid, config.localization, seed);
    filter.initialiseAt(*map.start_pose, diagonalCovariance(0.1, 0.1, 0.05));
    drive(sim, filter, config, 30.0, 30.0);
    // Teleport to the free cell farthest from the current pose with room for the robot.
    const DistanceField field(map.grid);
    Pose2 target = sim.truePose();
    double farthest = 0.0;
    for (int row = 0; row < map.grid.rows(); row += 4)
      for (int col = 0; col < map.grid.cols(); col += 4) {
        const Point2 c = map.grid.cellCentre({col, row});
        const double d = std::hypot(c.x - sim.truePose().x, c.y - sim.truePose().y);
        if (field.at({col, row}) >= 0.5 && d > farthest) {
          farthest = d;
          target = {c.x, c.y, 1.0};
        }
      }
    sim.teleport(target);
    const DriveResult r = drive(sim, filter, config, 60.0, 60.0);
    EXPECT_TRUE(r.all_finite);
    EXPECT_GT(filter.summary().relocalizations + filter.summary().recoveries, 0u) << seed;
    if (r.final_error < 0.25) ++recovered;
  }
  EXPECT_EQ(recovered, 4);
}

// A scan cast on the grid from `truth` (independent of the filter: the map module's caster).
LaserScan castScan(const OccupancyGrid& grid, const Pose2& truth, int beams) {
  LaserScan scan;
  scan.angle_min_rad = -degToRad(135.0);
  scan.angle_increment_rad = degToRad(270.0) / (beams - 1);
  scan.range_min_m = 0.08;
  scan.range_max_m = 10.0;
  for (int i = 0; i < beams; ++i) {
    const auto r = castRayOnGrid(grid, {truth.x, truth.y}, truth.theta + scan.beamAngle(i), 10.0);
    scan.ranges.push_back(r ? *r : std::numeric_limits<double>::infinity());
  }
  return scan;
}

void expectFinite(const MonteCarloLocalizer& filter) {
  EXPECT_TRUE(filter.estimate().isFinite());
  for (const Particle& p : filter.particles()) {
    ASSERT_TRUE(p.pose.isFinite());
    ASSERT_TRUE(std::isfinite(p.weight));
  }
}

// Feeds `scan` repeatedly while the odometry says the robot moves 0.2 m per scan.
void feed(MonteCarloLocalizer& filter, const LaserScan& scan, int scans) {
  for (int i = 0; i < scans; ++i) {
    OdometryReading odom;
    odom.pose = {0.2 * i, 0.0, 0.0};
    filter.addOdometry(odom);
    filter.addScan(scan);
  }
}

// Two closed rooms 6 x 4 m, 8 m apart, alike but for a box in room A by its west wall; a pillar
// in each breaks each room's own symmetry. Built cell by cell here, so the geometry is known.
OccupancyGrid twinRooms() {
  const double res = 0.05;
  OccupancyGrid grid(320, 120, res, {0.0, 0.0}, CellState::kOccupied);
  auto fill = [&](double x0, double y0, double x1, double y1, CellState state) {
    for (int row = static_cast<int>(y0 / res); row < static_cast<int>(y1 / res); ++row)
      for (int col = static_cast<int>(x0 / res); col < static_cast<int>(x1 / res); ++col)
        grid.set({col, row}, state);
  };
  for (double x0 : {1.0, 9.0}) {
    fill(x0, 1.0, x0 + 6.0, 5.0, CellState::kFree);
    fill(x0 + 4.0, 3.8, x0 + 4.4, 4.2, CellState::kOccupied);  // the pillar
  }
  fill(1.3, 2.8, 1.7, 3.2, CellState::kOccupied);  // only room A has the box
  return grid;
}

// Share of the particle weight within 0.5 m and 15 deg of `pose`.
double weightNear(const MonteCarloLocalizer& filter, const Pose2& pose) {
  double w = 0.0;
  for (const Particle& p : filter.particles())
    if (distance(p.pose, pose) < 0.5 && std::abs(angleDifference(p.pose.theta, pose.theta)) < 0.26)
      w += p.weight;
  return w;
}

// Global localization in room A at (3, 3) facing east: the box lies in the scanner's blind
// sector, so the twin pose (11, 3) in room B explains every scan as well as the truth, and
// both must keep their weight; once the robot turns west and the box's returns come into view
// (which the twin's map cannot explain), the twin must lose.
TEST(MonteCarloLocalizer, TwinRoomsKeepBothHypothesesUntilTheyDiffer) {
  const OccupancyGrid grid = twinRooms();
  Config config = testConfig(11);
  config.localization.global_candidates = 400000;
  config.localization.max_particles = 5000;
  MonteCarloLocalizer filter(grid, config.localization, 11);
  filter.initialiseGlobal();
  auto look = [&](double heading) {
    OdometryReading odom;
    odom.pose = {0.0, 0.0, heading};
    filter.addOdometry(odom);
    filter.addScan(castScan(grid, {3.0, 3.0, heading}, 100));
  };
  // Sway by 8 deg (updates need 6 deg of turning): the box stays within 180 +- 16 deg.
  for (int k = 0; k < 40; ++k) look(k % 2 ? degToRad(8.0) : 0.0);
  const double truth_share = weightNear(filter, {3.0, 3.0, 0.0});
  const double twin_share = weightNear(filter, {11.0, 3.0, 0.0});
  EXPECT_GT(truth_share, 0.2);
  EXPECT_GT(twin_share, 0.2);
  EXPECT_GT(truth_share + twin_share, 0.9);
  // Turn to face west in 8-degree steps, then sway there.
  double heading = 0.0;
  for (int k = 0; k < 23; ++k) look(heading += degToRad(8.0));
  for (int k = 0; k < 20; ++k) look(heading + (k % 2 ? degToRad(8.0) : 0.0));
  const Pose2 west{3.0, 3.0, normalizeAngle(heading)};
  EXPECT_GT(weightNear(filter, west), 0.95);
  EXPECT_LT(distance(filter.estimate(), west), 0.1);
}

// Shoved 0.85 m in room A (the filter not told), the robot faces east, the box behind it in the
// blind sector, so the twin pose in room B explains every scan as well as the truth. The poor fit
// starts a relocalization. Uniform candidates alone leave the two about even; with local
// candidates near the current particles the true pose takes nearly all the weight (a shove or a
// slip against an obstacle leaves the robot near where it thought: issue #19, office_2 seed 2).
TEST(MonteCarloLocalizer, ARelocalizationWithLocalCandidatesPrefersThePoseNearby) {
  const OccupancyGrid grid = twinRooms();
  Config config = testConfig(13);
  config.localization.global_candidates = 400000;
  config.localization.max_particles = 5000;
  // Every beam counts in the fit's watch: only the search is tested here.
  config.localization.relocalize_short_gate_m = 0.0;
  const Pose2 believed{3.0, 3.0, 0.0}, truth{3.6, 3.6, 0.0}, twin{11.6, 3.6, 0.0};
  // Drives 0.15 m forward and back by odometry while the scans come from the truth; returns the
  // weight near the truth and near the twin at the end.
  auto shoved = [&](int local_candidates) {
    config.localization.relocalize_local_candidates = local_candidates;
    MonteCarloLocalizer filter(grid, config.localization, 13);
    filter.initialiseAt(believed, diagonalCovariance(0.02, 0.02, 0.01));
    const int updates = 40;
    for (int k = 0; k < updates; ++k) {
      OdometryReading odom;
      odom.pose = {0.15 * (k % 2), 0.0, 0.0};
      filter.addOdometry(odom);
      filter.addScan(castScan(grid, {truth.x + 0.15 * (k % 2), truth.y, 0.0}, 100));
    }
    EXPECT_GE(filter.summary().relocalizations, 1u);
    const double dx = 0.15 * ((updates - 1) % 2);
    return std::pair{weightNear(filter, {truth.x + dx, truth.y, 0.0}),
                     weightNear(filter, {twin.x + dx, twin.y, 0.0})};
  };
  const auto [uniform_truth, uniform_twin] = shoved(0);
  EXPECT_GT(uniform_truth, 0.3);
  EXPECT_GT(uniform_twin, 0.3);
  const auto [local_truth, local_twin] = shoved(200000);
  EXPECT_GT(local_truth, 0.85);
  EXPECT_LT(local_twin, 0.1);
}

// The scan at `truth` with 3 of every 5 beams stopped 0.3 m away: a crowd of unmapped obstacles.
LaserScan crowdedScan(const OccupancyGrid& grid, const Pose2& truth) {
  LaserScan scan = castScan(grid, truth, 100);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
    if (i % 5 < 3) scan.ranges[i] = 0.3;
  return scan;
}

// A crowd of unmapped obstacles 0.3 m away hides 60% of the beams while the robot turns on the
// spot at its true pose: the poor fit must not start a global search until 4 x
// relocalize_updates updates have passed (a stop in front of marbles); the same poor fit while
// driving relocalize_travel_m does start one after relocalize_updates updates.
TEST(MonteCarloLocalizer, PoorFitWhileTurningOnTheSpotWaitsLonger) {
  const LoadedMap map = maze();
  const Pose2 start = *map.start_pose;
  Config config = testConfig(12);
  // The crowd stands for any poor fit here: the gate that tells unmapped obstacles from a wrong
  // pose (ShortReturnsOfUnmappedObstaclesStartNoRelocalization) is off.
  config.localization.relocalize_short_gate_m = 0.0;
  const int n = config.localization.relocalize_updates;
  auto crowded = [&](const Pose2& truth) { return crowdedScan(map.grid, truth); };
  MonteCarloLocalizer turning(map.grid, config.localization, 12);
  turning.initialiseAt(start, diagonalCovariance(0.02, 0.02, 0.01));
  for (int k = 0; k <= 4 * n - 2; ++k) {
    OdometryReading odom;
    odom.pose = {0.0, 0.0, degToRad(7.0) * k};
    turning.addOdometry(odom);
    turning.addScan(crowded({start.x, start.y, normalizeAngle(start.theta + degToRad(7.0) * k)}));
  }
  EXPECT_EQ(turning.summary().relocalizations, 0u);
  EXPECT_GE(turning.summary().updates, static_cast<std::size_t>(2 * n));
  // Driving: the odometry says 0.15 m forward, then back, scan after scan (travel accumulates,
  // the pose stays at the start, where the scans are cast).
  MonteCarloLocalizer driving(map.grid, config.localization, 12);
  driving.initialiseAt(start, diagonalCovariance(0.02, 0.02, 0.01));
  for (int k = 0; k <= n + 1; ++k) {
    OdometryReading odom;
    odom.pose = {0.15 * (k % 2), 0.0, 0.0};
    driving.addOdometry(odom);
    driving.addScan(crowded(start));
  }
  EXPECT_EQ(driving.summary().relocalizations, 1u);
}

// The same crowd of unmapped obstacles while the robot drives at its true pose: the beams it
// stops short of the map's walls are no evidence of a wrong pose, so no global search starts
// (issue #19: boxes and people). The scans are cast on the map from the truth, so the filter
// has the right pose throughout.
TEST(MonteCarloLocalizer, ShortReturnsOfUnmappedObstaclesStartNoRelocalization) {
  const LoadedMap map = maze();
  const Pose2 start = *map.start_pose;
  const Config config = testConfig(12);
  ASSERT_GT(config.localization.relocalize_short_gate_m, 0.0);
  const int n = config.localization.relocalize_updates;
  MonteCarloLocalizer driving(map.grid, config.localization, 12);
  driving.initialiseAt(start, diagonalCovariance(0.02, 0.02, 0.01));
  for (int k = 0; k <= 4 * n; ++k) {
    OdometryReading odom;
    odom.pose = {0.15 * (k % 2), 0.0, 0.0};
    driving.addOdometry(odom);
    LaserScan scan = castScan(map.grid, start, 100);
    for (std::size_t i = 0; i < scan.ranges.size(); ++i)
      if (i % 5 < 3 && scan.ranges[i] > 0.8) scan.ranges[i] = 0.3;
    driving.addScan(scan);
  }
  EXPECT_GE(driving.summary().updates, static_cast<std::size_t>(2 * n));
  EXPECT_EQ(driving.summary().relocalizations, 0u);
  EXPECT_LT(driving.lastEstimate().beam_inlier_fraction, config.localization.relocalize_fraction);
}

// One closed room 8 x 8 m (walls 0.5 m thick), its centre at (4.5, 4.5): from the centre every
// beam meets a wall 4-5.7 m away at under 45 degrees of incidence. Built cell by cell here.
OccupancyGrid squareRoom() {
  const double res = 0.05;
  OccupancyGrid grid(180, 180, res, {0.0, 0.0}, CellState::kOccupied);
  for (int row = 10; row < 170; ++row)
    for (int col = 10; col < 170; ++col) grid.set({col, row}, CellState::kFree);
  return grid;
}

// A scan from the room's centre in which, of every 5 beams, 2 stop at 0.3 m (unmapped
// obstacles, left out of the fit that decides) and 1 ends 0.25 m short of its wall (at under 45
// degrees of incidence, over 0.17 m from it: neither fitting nor gated). By hand: of the 60
// beams 24 fit (40%), and 24 of the 36 judged (67%): what a pose in a look-alike room 10-30 m
// off gave in the realistic world (issue #19).
LaserScan twoThirdsOfTheJudgedBeamsFit(const OccupancyGrid& grid, const Pose2& truth) {
  LaserScan scan = castScan(grid, truth, 60);  // max_beams: the filter uses every beam
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (i % 5 < 2) scan.ranges[i] = 0.3;
    if (i % 5 == 2) scan.ranges[i] -= 0.25;
  }
  return scan;
}

// Drives 0.15 m forward and back (travel accumulates, the truth stays at `start`), feeding
// scans(k) for update k; returns the relocalizations.
template <class Scans>
std::uint64_t relocalizationsWhileDriving(const OccupancyGrid& grid, const Pose2& start,
                                          const LocalizationOptions& options, int updates,
                                          Scans scans) {
  MonteCarloLocalizer filter(grid, options, 12);
  filter.initialiseAt(start, diagonalCovariance(0.02, 0.02, 0.01));
  for (int k = 0; k < updates; ++k) {
    OdometryReading odom;
    odom.pose = {0.15 * (k % 2), 0.0, 0.0};
    filter.addOdometry(odom);
    filter.addScan(scans(k));
  }
  return filter.summary().relocalizations;
}

// relocalize_known_start_updates: a pose tracked from a given start, no global search since,
// starts one after that many poor-fit updates while driving, not relocalize_updates (the same
// crowd, n + 2 scans start one with the default: PoorFitWhileTurningOnTheSpotWaitsLonger).
TEST(MonteCarloLocalizer, APoseTrackedFromAGivenStartWaitsItsOwnCountOfPoorFits) {
  const LoadedMap map = maze();
  const Pose2 start = *map.start_pose;
  Config config = testConfig(12);
  config.localization.relocalize_short_gate_m = 0.0;
  const int n = config.localization.relocalize_updates;
  config.localization.relocalize_known_start_updates = n + 5;
  auto crowded = [&](int) { return crowdedScan(map.grid, start); };
  EXPECT_EQ(relocalizationsWhileDriving(map.grid, start, config.localization, n + 2, crowded), 0u);
  EXPECT_EQ(relocalizationsWhileDriving(map.grid, start, config.localization, n + 7, crowded), 1u);
}

// The fit among the beams not stopped short is judged against relocalize_map_fraction when set:
// 67% passes the default (relocalize_fraction, 50%) and fails 80%.
TEST(MonteCarloLocalizer, TheMapBeamFractionDecidesWhetherAPartialFitIsAWrongPose) {
  const OccupancyGrid room = squareRoom();
  const Pose2 start{4.5, 4.5, 0.0};
  Config config = testConfig(12);
  const int n = config.localization.relocalize_updates;
  const LaserScan scan = twoThirdsOfTheJudgedBeamsFit(room, start);
  auto same = [&](int) { return scan; };
  EXPECT_EQ(relocalizationsWhileDriving(room, start, config.localization, 2 * n, same), 0u);
  config.localization.relocalize_map_fraction = 0.8;
  EXPECT_GE(relocalizationsWhileDriving(room, start, config.localization, 2 * n, same), 1u);
}

// Every fourth scan fits wholly: with relocalize_streak_leak 0 it ends the streak and no global
// search starts in 4n updates; with 1 the streak grows by 2 every 4 updates and one starts.
TEST(MonteCarloLocalizer, ALeakingStreakNoticesAWrongPoseThatFitsNowAndThen) {
  const OccupancyGrid room = squareRoom();
  const Pose2 start{4.5, 4.5, 0.0};
  Config config = testConfig(12);
  config.localization.relocalize_map_fraction = 0.8;
  const int n = config.localization.relocalize_updates;
  const LaserScan partial = twoThirdsOfTheJudgedBeamsFit(room, start);
  const LaserScan whole = castScan(room, start, 60);
  auto mixed = [&](int k) { return k % 4 == 3 ? whole : partial; };
  EXPECT_EQ(relocalizationsWhileDriving(room, start, config.localization, 4 * n, mixed), 0u);
  config.localization.relocalize_streak_leak = 1;
  EXPECT_GE(relocalizationsWhileDriving(room, start, config.localization, 4 * n, mixed), 1u);
}

TEST(MonteCarloLocalizer, AllBeamsAtMaxRangeOrNaNNeverGiveNaN) {
  const LoadedMap map = maze();
  MonteCarloLocalizer filter(map.grid, LocalizationOptions{}, 1);
  filter.initialiseAt(*map.start_pose, diagonalCovariance(0.1, 0.1, 0.1));
  LaserScan scan = castScan(map.grid, *map.start_pose, 100);
  for (double& r : scan.ranges) r = std::numeric_limits<double>::infinity();
  feed(filter, scan, 5);
  expectFinite(filter);
  for (double& r : scan.ranges) r = std::numeric_limits<double>::quiet_NaN();
  feed(filter, scan, 5);
  expectFinite(filter);
  for (double& r : scan.ranges) r = 10.0;  // exactly max range: no return
  feed(filter, scan, 5);
  expectFinite(filter);
  EXPECT_EQ(filter.summary().updates, 0u);  // nothing usable, nothing updated
  EXPECT_GT(filter.summary().rejected_readings, 0u);
  // NaN odometry is rejected, not integrated.
  OdometryReading bad;
  bad.pose = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  filter.addOdometry(bad);
  expectFinite(filter);
}

TEST(MonteCarloLocalizer, ZeroWeightCollapseReportsLostAndStaysFinite) {
  const LoadedMap map = maze();
  LocalizationOptions options;
  options.z_rand = 0.0;  // a beam far from every wall now has likelihood exactly 0
  options.sigma_hit_m = 0.01;
  MonteCarloLocalizer filter(map.grid, options, 2);
  filter.initialiseAt(*map.start_pose, diagonalCovariance(0.01, 0.01, 0.01));
  // Beams that end beyond the map from every particle: all weights 0.
  LaserScan scan = castScan(map.grid, *map.start_pose, 30);
  for (double& r : scan.ranges) r = 9.9;
  scan.range_max_m = 10.0;
  feed(filter, scan, 3);
  expectFinite(filter);
  EXPECT_GT(filter.summary().weight_collapses, 0u);
  EXPECT_EQ(filter.status(), LocalizerStatus::kLost);
  EXPECT_EQ(filter.lastEstimate().status, LocalizerStatus::kLost);
}

TEST(MonteCarloLocalizer, EmptyMapNeverCrashes) {
  const OccupancyGrid empty;
  MonteCarloLocalizer filter(empty, LocalizationOptions{}, 3);
  filter.initialiseGlobal();
  EXPECT_EQ(filter.status(), LocalizerStatus::kLost);
  LaserScan scan;
  scan.angle_increment_rad = 0.1;
  scan.range_max_m = 10.0;
  scan.ranges.assign(20, 2.0);
  feed(filter, scan, 3);
  expectFinite(filter);
  filter.initialiseAt({1.0, 1.0, 0.0}, diagonalCovariance(0.1, 0.1, 0.1));
  feed(filter, scan, 3);
  expectFinite(filter);

  // An all-free map (no walls to localize on) is as uninformative; still finite.
  const OccupancyGrid open(50, 50, 0.1, {0.0, 0.0});
  MonteCarloLocalizer on_open(open, LocalizationOptions{}, 4);
  on_open.initialiseGlobal();
  feed(on_open, scan, 3);
  expectFinite(on_open);
}

// The const accessors change no state: the statuses they return are the current one without
// any call to status() first, and calling them repeatedly changes nothing.
TEST(MonteCarloLocalizer, ConstAccessorsReportTheCurrentStatus) {
  const LoadedMap map = maze();
  MonteCarloLocalizer filter(map.grid, LocalizationOptions{}, 5);
  const MonteCarloLocalizer& view = filter;
  auto expectStatus = [&](LocalizerStatus expected) {
    EXPECT_EQ(view.lastEstimate().status, expected);
    EXPECT_EQ(view.summary().status, expected);
    EXPECT_EQ(view.status(), expected);
  };
  expectStatus(LocalizerStatus::kNotInitialised);
  filter.initialiseAt(*map.start_pose, diagonalCovariance(0.05, 0.05, 0.05));
  expectStatus(LocalizerStatus::kTracking);
  filter.initialiseGlobal();
  expectStatus(LocalizerStatus::kConverging);
  feed(filter, castScan(map.grid, *map.start_pose, 100), 3);
  expectStatus(view.status());
  const std::vector<Particle> before = view.particles();
  const double probability = view.recoveryProbability();
  expectStatus(view.status());
  EXPECT_EQ(view.particles().size(), before.size());
  EXPECT_EQ(view.particles().front().pose.x, before.front().pose.x);
  EXPECT_EQ(view.recoveryProbability(), probability);
}

TEST(MonteCarloLocalizer, SameSeedSameParticles) {
  const LoadedMap map = maze();
  auto run = [&](std::uint64_t seed) {
    MonteCarloLocalizer filter(map.grid, LocalizationOptions{}, seed);
    filter.initialiseAt(*map.start_pose, diagonalCovariance(0.2, 0.2, 0.1));
    feed(filter, castScan(map.grid, *map.start_pose, 100), 4);
    return filter.particles();
  };
  const auto a = run(9), b = run(9), c = run(10);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.x, b[i].pose.x);
    EXPECT_EQ(a[i].pose.theta, b[i].pose.theta);
  }
  EXPECT_NE(a[0].pose.x, c[0].pose.x);
}

TEST(MonteCarloLocalizer, OptionsAreValidated) {
  const OccupancyGrid grid(10, 10, 0.1, {0.0, 0.0});
  LocalizationOptions o;
  o.min_particles = 600;
  o.max_particles = 500;
  EXPECT_THROW(MonteCarloLocalizer(grid, o, 1), InputError);
  o = {};
  o.z_hit = 0.0;
  o.z_rand = 0.0;
  EXPECT_THROW(MonteCarloLocalizer(grid, o, 1), InputError);
  o = {};
  o.sigma_hit_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MonteCarloLocalizer(grid, o, 1), InputError);
  MonteCarloLocalizer ok(grid, LocalizationOptions{}, 1);
  EXPECT_NO_THROW(validateLocalizationOptions(LocalizationOptions{}));
  EXPECT_THROW(ok.initialiseAt({0.5, 0.5, 0.0}, {-1, 0, 0, 0, 1, 0, 0, 0, 1}), InputError);
  EXPECT_THROW(ok.initialiseAt({std::nan(""), 0.5, 0.0}, diagonalCovariance(0.1, 0.1, 0.1)),
               InputError);
}

// The ranges are the schema's (config_schema.h), and the message is worded as loadConfig's.
TEST(MonteCarloLocalizer, RangeErrorsNameKeyValueAndTheSchemasRange) {
  auto message = [](const LocalizationOptions& o) {
    try {
      validateLocalizationOptions(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LocalizationOptions o;
  o.max_particles = 0;
  EXPECT_EQ(message(o),
            "localization options: localization.max_particles = 0 is out of range; expected [1, "
            "1e+06]");
  o = {};
  o.beam_exponent = 0.0;
  EXPECT_EQ(
      message(o),
      "localization options: localization.beam_exponent = 0 is out of range; expected (0, 1]");
  o = {};
  o.hypothesis_min_particles = 0;
  EXPECT_NE(message(o).find("localization.hypothesis_min_particles = 0"), std::string::npos);
  o = {};
  o.min_particles = 600;
  o.max_particles = 500;
  EXPECT_EQ(message(o),
            "localization.min_particles = 600 is above localization.max_particles = 500; expected "
            "min <= max");
}

}  // namespace
}  // namespace marblebot
