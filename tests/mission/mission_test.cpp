// The mission's phase machine without a simulator: a room built here, beliefs, scans and
// marble detections made by hand, and the Mission driven through its Behaviour API the way
// the episode drives it (collector, frames, then a decision per scan). Each test checks the
// phases, events, counters and commands the rules in mission.h and config.h give.
#include "marblebot/mission/mission.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "marblebot/map/raster.h"
#include "marblebot/vision/marble_map.h"
#include "test_scans.h"

namespace marblebot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTick = 0.1;  // one decision per scan, 10 Hz

// An empty 8 x 6 m room (the grid's border is its wall), 5 cm cells, origin (0, 0).
OccupancyGrid room() {
  return OccupancyGrid(160, 120, 0.05, {0.0, 0.0});
}

// The defaults with issue #18's strategies off (the tests before them check the plain phase
// machine; those after switch each on alone).
MissionSetup setup() {
  MissionSetup s = missionSetupFromConfig(Config{});
  s.avoidance.rules_file = std::string(MARBLEBOT_SOURCE_DIR) + "/config/avoidance.fll";
  s.mission.view_turns = s.mission.skip_seen_nodes = s.mission.fetch_on_the_way = false;
  s.mission.look_turn_rate_rad_s = 0.8;
  s.mission.frame_rate_turning_hz = 4.0;
  s.mission.view_frame_range_m = 8.0;
  s.mission.fetch_min_observations_at_end = 2;
  return s;
}

MissionOptions straightOnly(bool avoidance = false) {
  MissionOptions o;
  o.ompl = false;  // no OMPL: straight segments (and chains) only
  o.avoidance = avoidance;
  return o;
}

// The default lidar (200 beams over 270 deg, 0.1 m ahead of the centre) cast on the grid: every
// return is one the map explains.
LaserScan scanOn(const OccupancyGrid& grid, const Pose2& pose) {
  return test_scans::scanOf(grid, pose);
}

// A detection made by hand: bearing and range of the sphere centre from the optical centre.
MarbleDetection detectionOf(const MissionSetup& s, const Pose2& robot, Point2 marble) {
  const Point2 p = robot.inverse().transform(marble);  // robot frame
  const double dx = p.x - s.camera.mount_x_m, dy = p.y;
  const double dz = s.vision.marble_radius_m - s.camera.mount_height_m;
  MarbleDetection d;
  d.range_m = std::sqrt(dx * dx + dy * dy + dz * dz);
  d.bearing_rad = std::atan2(dy, dx);
  d.position_robot = {p.x, p.y, s.vision.marble_radius_m};
  return d;
}

bool hasEvent(const Mission& m, const std::string& part) {
  for (const MissionEvent& e : m.events())
    if (e.text.find(part) != std::string::npos) return true;
  return false;
}

// Drives a Mission the way the episode does, on a hand-made belief.
struct Harness {
  explicit Harness(MissionOptions options = straightOnly(), MissionSetup s = setup(),
                   Pose2 start = {1.0, 1.0, 0.0})
      : config(s),
        grid(room()),
        marbles(s.camera, s.vision),
        mission(grid, s, options, start),
        pose(start) {}

  Perception now(const LaserScan* scan) const {
    Perception p;
    p.t_s = t;
    p.belief = {pose, sd, 0.01, lost};
    p.scan = scan;
    p.marbles = &marbles;
    return p;
  }
  // One decision on a scan cast from the current estimate; the clock moves on one tick.
  VelocityCommand decide() { return decideOn(scanOn(grid, pose)); }
  VelocityCommand decideOn(const LaserScan& scan) {
    const std::optional<VelocityCommand> c = mission.decide(now(&scan));
    t += kTick;
    EXPECT_TRUE(c.has_value());
    return c.value_or(VelocityCommand{});
  }
  // A camera frame from the current estimate that sees `seen` (world m).
  void frame(const std::vector<Point2>& seen) {
    std::vector<MarbleDetection> kept;
    for (Point2 m : seen) kept.push_back(detectionOf(config, pose, m));
    marbles.addObservations(kept, pose);
    mission.frameTaken(now(nullptr), kept);
  }
  void collector() { mission.collectorTriggered(now(nullptr)); }
  // Moves the estimate along the path being followed, step_m per decision, while `phase` lasts.
  void followPath(MissionPhase phase, double step_m = 0.25) {
    ASSERT_NE(mission.currentPath(), nullptr);
    const std::vector<Point2> path = *mission.currentPath();
    for (std::size_t i = 1; i < path.size() && mission.phase() == phase; ++i) {
      const double length = distance(path[i - 1], path[i]);
      const double heading = std::atan2(path[i].y - path[i - 1].y, path[i].x - path[i - 1].x);
      for (double s = 0.0; s < length && mission.phase() == phase; s += step_m) {
        const double f = std::min(1.0, (s + step_m) / length);
        pose = {path[i - 1].x + f * (path[i].x - path[i - 1].x),
                path[i - 1].y + f * (path[i].y - path[i - 1].y), heading};
        decide();
      }
    }
    for (int k = 0; k < 5 && mission.phase() == phase; ++k) decide();  // at the end
  }
  // Turns the estimate on the spot, step_rad per decision, while the look-around lasts;
  // returns the turn commands it got.
  int lookAround(double step_rad = 0.4) {
    int turns = 0;
    while (mission.phase() == MissionPhase::kLookAround && turns < 1000) {
      pose.theta = normalizeAngle(pose.theta + step_rad);
      const VelocityCommand c = decide();
      if (mission.phase() != MissionPhase::kLookAround) break;
      EXPECT_EQ(c.speed_m_s, 0.0);
      EXPECT_EQ(c.turn_rate_rad_s, config.mission.look_turn_rate_rad_s);
      ++turns;
    }
    return turns;
  }
  Point2 goal() const { return mission.currentPath()->back(); }

  MissionSetup config;
  OccupancyGrid grid;
  MarbleMap marbles;
  Mission mission;
  Pose2 pose;
  double t = 0.0, sd = 0.05;
  bool lost = false;
};

TEST(Mission, TheRoomHasOneNodeAndTheFirstDecisionPlansTheLegToIt) {
  Harness h;
  ASSERT_EQ(h.mission.routeOrder().size(), 1u);  // one room: the tests below rely on it
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  EXPECT_FALSE(h.mission.finished());
  const VelocityCommand c = h.decide();
  EXPECT_EQ(h.mission.counters().plans, 1);
  EXPECT_EQ(h.mission.counters().decisions, 1);
  ASSERT_NE(h.mission.currentPath(), nullptr);
  EXPECT_EQ(h.mission.currentPath()->size(), 2u);  // open room: one straight segment
  EXPECT_EQ(h.mission.currentPath()->front().x, 1.0);
  EXPECT_EQ(h.mission.pathsDriven().size(), 1u);
  EXPECT_TRUE(c.speed_m_s > 0.0 ||
              c.turn_rate_rad_s != 0.0);  // the follower drives (or turns towards the node)
  // Camera: 1 Hz between nodes.
  EXPECT_TRUE(h.mission.wantsFrame(h.t));
  h.frame({});
  EXPECT_FALSE(h.mission.wantsFrame(h.t + 0.5));
  EXPECT_TRUE(h.mission.wantsFrame(h.t + 1.0));
  EXPECT_EQ(h.mission.counters().frames, 1);
}

TEST(Mission, ArrivalAtTheNodeStartsTheLookAroundAndItsEndCompletesTheMission) {
  Harness h;
  h.decide();
  const int node = h.mission.routeOrder()[0];
  h.followPath(MissionPhase::kDriveToNode);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kLookAround);
  EXPECT_TRUE(h.mission.nodes()[node].visited);
  EXPECT_LT(distance({h.pose.x, h.pose.y}, h.mission.pathsDriven()[0].back()),
            h.config.control.goal_tolerance_m);
  // Camera: 4 Hz while turning, the first frame at once.
  EXPECT_TRUE(h.mission.wantsFrame(h.t));
  h.frame({});
  EXPECT_FALSE(h.mission.wantsFrame(h.t + 0.2));
  EXPECT_TRUE(h.mission.wantsFrame(h.t + 0.25));
  // 0.4 rad per decision: 320 deg = 5.585 rad is reached at the 14th, after 13 turns.
  EXPECT_EQ(h.lookAround(0.4), 13);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
  EXPECT_TRUE(h.mission.finished());
  EXPECT_EQ(h.mission.events().back().text,
            "route done and no mapped marble left to fetch: mission complete");
  EXPECT_EQ(h.mission.counters().fetched_marbles, 0);
  EXPECT_EQ(h.mission.counters().skipped_nodes, 0);
  EXPECT_EQ(h.mission.currentPath(), nullptr);
  const VelocityCommand after = h.decide();
  EXPECT_EQ(after.speed_m_s, 0.0);
  EXPECT_EQ(after.turn_rate_rad_s, 0.0);
}

TEST(Mission, AMarbleSeenTwiceIsFetchedAfterTheLookAroundAndOneSeenOnceIsNot) {
  Harness h;
  const Point2 twice{6.5, 4.5}, once{6.5, 1.5};
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kLookAround);
  h.frame({twice, once});
  h.pose.theta += 0.3;
  h.frame({twice});
  ASSERT_EQ(h.marbles.marbles().size(), 2u);
  h.lookAround();
  ASSERT_EQ(h.mission.phase(), MissionPhase::kFetchMarble);
  EXPECT_NEAR(h.goal().x, twice.x, 1e-6);
  EXPECT_NEAR(h.goal().y, twice.y, 1e-6);
  EXPECT_EQ(h.mission.counters().plans, 2);
  // Camera: 2 Hz on the way to a marble.
  h.frame({});
  EXPECT_FALSE(h.mission.wantsFrame(h.t + 0.4));
  EXPECT_TRUE(h.mission.wantsFrame(h.t + 0.5));
  // Within fetch_reach_m (0.45 m) of the marble it counts as fetched; the one seen once is
  // not worth fetching, so the mission ends.
  h.followPath(MissionPhase::kFetchMarble);
  EXPECT_LT(distance({h.pose.x, h.pose.y}, twice), h.config.mission.fetch_reach_m);
  EXPECT_EQ(h.mission.counters().fetched_marbles, 1);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
  EXPECT_EQ(h.mission.counters().plans, 2);
}

TEST(Mission, AStuckRobotTurnsToTheMostOpenBearingThenReplans) {
  // The ring of returns below is unexplained by the map: with mission.blocked_passages it would
  // be marked blocked (the next test); here the robot is only stuck.
  MissionSetup s = setup();
  s.mission.blocked_passages = false;
  Harness h(straightOnly(), s);
  // Every beam 1 m except five around beam 120 (bearing +0.485 rad): the most open direction.
  LaserScan scan = scanOn(h.grid, h.pose);
  for (double& r : scan.ranges) r = 1.0;
  for (int i = 118; i <= 122; ++i) scan.ranges[i] = 9.0;
  const double open = scan.beamAngle(120);
  ASSERT_LT(h.config.control.heading_gain * open, h.config.robot.max_turn_rate_rad_s);
  h.decideOn(scan);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  // The estimate does not move: stuck once stuck_window_s (10 s) has passed.
  int decisions = 0;
  while (h.mission.phase() == MissionPhase::kDriveToNode && decisions < 200) {
    h.decideOn(scan);
    ++decisions;
  }
  ASSERT_EQ(h.mission.phase(), MissionPhase::kBackOff);
  EXPECT_GE(decisions * kTick, h.config.mission.stuck_window_s - 1e-6);
  EXPECT_LE(decisions * kTick, h.config.mission.stuck_window_s + 2 * kTick);
  EXPECT_EQ(h.mission.counters().stuck_backoffs, 1);
  EXPECT_TRUE(hasEvent(h.mission, "stuck near (1, 1): turning to open space and replanning"));
  // Turning on the spot towards it: heading_gain * error, within the turn-rate limit.
  const VelocityCommand turn = h.decideOn(scan);
  EXPECT_EQ(turn.speed_m_s, 0.0);
  EXPECT_NEAR(turn.turn_rate_rad_s, h.config.control.heading_gain * open, 1e-12);
  EXPECT_EQ(h.mission.currentPath(), nullptr);
  EXPECT_FALSE(h.mission.wantsFrame(h.t + 100.0));  // no frames while backing off
  // Within backoff_heading_tolerance_rad (0.15) of it: replan the same node.
  h.pose.theta = open - 0.1;
  h.decideOn(scan);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  EXPECT_EQ(h.mission.counters().plans, 2);
  EXPECT_EQ(h.mission.pathsDriven().size(), 2u);
}

// mission.mark_when_stuck: a red cylinder (radius 0.16 m) 0.85 m to the robot's left, 0.7 m off
// its path to the room's node (the blocked-passage check looks only across the path), and the
// estimate does not move: stuck. Only with the key are the cylinder's returns marked as a
// blockage when the back-off starts, the blockage's ends on its face; the leg after the back-off
// is planned on the planning map with it.
TEST(Mission, WhatHeldAStuckRobotIsMarkedBlockedOnlyWhenAsked) {
  for (const bool mark : {false, true}) {
    MissionSetup s = setup();
    s.mission.mark_when_stuck = mark;
    Harness h(straightOnly(), s);
    const Point2 cylinder{1.0, 1.85};
    const double radius = 0.16;
    const LaserScan scan = test_scans::scanOf(h.grid, h.pose, {{cylinder, radius}});
    h.decideOn(scan);
    ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    for (int k = 0; k < 200 && h.mission.phase() == MissionPhase::kDriveToNode; ++k)
      h.decideOn(scan);
    ASSERT_EQ(h.mission.phase(), MissionPhase::kBackOff) << mark;
    EXPECT_EQ(h.mission.counters().stuck_backoffs, 1);
    EXPECT_EQ(h.mission.counters().stuck_marked, mark ? 1 : 0);
    ASSERT_EQ(h.mission.blockedPassages().size(), mark ? 1u : 0u);
    EXPECT_EQ(hasEvent(h.mission, "stuck beside"), mark);
    if (!mark) continue;
    for (const Point2 end : {h.mission.blockedPassages()[0].a, h.mission.blockedPassages()[0].b})
      EXPECT_NEAR(distance(end, cylinder), radius, 0.01);
    for (int k = 0; k < 100 && h.mission.phase() == MissionPhase::kBackOff; ++k) h.decideOn(scan);
    EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    ASSERT_NE(h.mission.currentPath(), nullptr);
    for (const Point2& p : *h.mission.currentPath())
      EXPECT_GE(distance(p, cylinder) - radius, h.config.robot.radius_m);
  }
}

TEST(Mission, ReturnsTheMapDoesNotExplainAcrossThePathAreMarkedAndTheNodesBehindSkipped) {
  Harness h;  // mission.blocked_passages on (the default), persistence 1 s
  // Something all round the robot 1 m away that the room's map does not have: the path to the
  // first node crosses it.
  LaserScan scan = scanOn(h.grid, h.pose);
  for (double& r : scan.ranges) r = 1.0;
  h.decideOn(scan);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  int decisions = 0;
  while (h.mission.counters().passages_blocked == 0 && decisions < 100) {
    h.decideOn(scan);
    ++decisions;
  }
  ASSERT_EQ(h.mission.counters().passages_blocked, 1);
  EXPECT_GE(decisions * kTick, h.config.mission.blocked_persist_s - 1e-6);
  EXPECT_LE(decisions * kTick, h.config.mission.blocked_persist_s + 2 * kTick);
  ASSERT_EQ(h.mission.blockedPassages().size(), 1u);
  EXPECT_NEAR(distance(h.mission.blockedPassages()[0].a, Point2{1.1, 1.0}), 1.0, 0.01);
  // No path to the node beyond the ring: the robot stands still blocked_wait_s for it to clear.
  EXPECT_EQ(h.mission.phase(), MissionPhase::kWaitForPassage);
  EXPECT_TRUE(hasEvent(h.mission, "marked blocked: waiting up to 10 s for them to clear"));
  for (decisions = 0; h.mission.phase() == MissionPhase::kWaitForPassage && decisions < 300;
       ++decisions) {
    const VelocityCommand c = h.decideOn(scan);
    EXPECT_EQ(c.speed_m_s, 0.0);
    EXPECT_EQ(c.turn_rate_rad_s, 0.0);
  }
  EXPECT_NEAR(decisions * kTick, h.config.mission.blocked_wait_s, 2 * kTick);
  // Every node lies beyond the ring: each is left for the route's end. There the marks are
  // forgotten and the goals tried again; the ring, still there, is found again after the
  // persistence and the robot waits again. Three rounds of that (the ring could have been people
  // standing), then every node is skipped with the reason.
  const int nodes = static_cast<int>(h.mission.nodes().size());
  EXPECT_EQ(h.mission.counters().goals_left_for_later, nodes);
  EXPECT_TRUE(hasEvent(h.mission, "left for the route's end"));
  EXPECT_TRUE(hasEvent(h.mission, "trying again the " + std::to_string(nodes) + " node(s)"));
  EXPECT_FALSE(h.mission.finished());
  for (decisions = 0; !h.mission.finished() && decisions < 1000; ++decisions) h.decideOn(scan);
  EXPECT_TRUE(h.mission.finished());
  EXPECT_GE(decisions * kTick, 3 * h.config.mission.blocked_wait_s);
  EXPECT_EQ(h.mission.counters().passages_blocked, 4);
  EXPECT_EQ(h.mission.counters().skipped_nodes, nodes);
  EXPECT_EQ(h.mission.counters().goals_left_for_later, 3 * nodes);
  EXPECT_TRUE(hasEvent(h.mission, "no path on the planning map with 1 passage marked blocked"));
  EXPECT_EQ(h.mission.counters().stuck_backoffs, 0);
}

// mission.blocked_spare_masked_only: a red box's face across the path 1.5 m ahead, taken for a
// marble (mapped there from two frames). Returns near a pending marble are spared by the
// blocked-passage check, so the box never blocks the way (office_6 seed 2 of issue #19 stood
// before one 65 s, then touched it); with the key only the marbles avoidance masks are spared,
// and the box, never judged round, is marked blocked after the persistence. A true marble
// there (its returns round) is spared either way.
TEST(Mission, ARedBoxTakenForAMarbleBlocksTheWayOnlyWhenOnlyMaskedMarblesAreSpared) {
  for (const bool spare_masked : {false, true})
    for (const bool box : {false, true}) {
      MissionSetup s = setup();
      s.mission.reject_unround_marbles = true;
      s.mission.mask_only_round_marbles = true;
      s.mission.round_fit_max_rms_m = 0.02;
      s.mission.reject_unround_scans = 100;  // not dropped as not round meanwhile
      s.mission.blocked_spare_masked_only = spare_masked;
      Harness h(straightOnly(), s);
      h.decide();
      ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
      const double heading = std::atan2(h.goal().y - h.pose.y, h.goal().x - h.pose.x);
      h.pose.theta = heading;
      const Point2 ahead{std::cos(heading), std::sin(heading)};
      const Point2 marble{h.pose.x + 2.1 * ahead.x, h.pose.y + 2.1 * ahead.y};
      h.frame({marble});
      h.frame({marble});
      ASSERT_EQ(h.marbles.marbles().size(), 1u);
      const Point2 mapped = h.marbles.marbles()[0].position;
      // The box's face 1.5 m ahead of the scanner (as the marble's near side would be).
      const test_scans::Box red{
          {mapped.x - 0.3 * ahead.x, mapped.y - 0.3 * ahead.y}, 0.1, 0.3, heading};
      const LaserScan scan = box ? test_scans::scanOf(h.grid, h.pose, {}, {red})
                                 : test_scans::scanOf(h.grid, h.pose, {{mapped, 0.5}});
      for (int k = 0; k < 30; ++k) h.decideOn(scan);
      EXPECT_EQ(h.mission.counters().passages_blocked, spare_masked && box ? 1 : 0)
          << spare_masked << box;
    }
}

TEST(Mission, ABlockageThatClearsWhileTheRobotWaitsCostsNoGoal) {
  Harness h;
  // The ring of the test above, there until the robot waits; then gone (people who walked on):
  // the lidar sees the room's walls through it.
  LaserScan ring = scanOn(h.grid, h.pose);
  for (double& r : ring.ranges) r = 1.0;
  h.decideOn(ring);
  for (int k = 0; h.mission.phase() != MissionPhase::kWaitForPassage && k < 100; ++k)
    h.decideOn(ring);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kWaitForPassage);
  const int plans = h.mission.counters().plans;
  h.decideOn(ring);  // still there: the robot keeps waiting
  EXPECT_EQ(h.mission.phase(), MissionPhase::kWaitForPassage);
  h.decideOn(scanOn(h.grid, h.pose));
  EXPECT_TRUE(hasEvent(h.mission, "seen through: no longer marked in the planning map"));
  EXPECT_TRUE(hasEvent(h.mission, "a blockage cleared: planning again"));
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  EXPECT_EQ(h.mission.counters().plans, plans + 1);
  EXPECT_EQ(h.mission.blockedPassages().size(), 1u);  // the record of it stays
  EXPECT_EQ(h.mission.counters().goals_left_for_later, 0);
  EXPECT_EQ(h.mission.counters().skipped_nodes, 0);
}

TEST(Mission, ANodeIsSkippedAfterMaxAttempts) {
  Harness h;
  const int node = h.mission.routeOrder()[0];
  int decisions = 0;  // the estimate never moves: stuck, back off (3 s), replan, ...
  while (!h.mission.finished() && decisions < 1000) {
    h.decide();
    ++decisions;
  }
  ASSERT_TRUE(h.mission.finished());
  const int attempts = h.config.mission.max_attempts;
  EXPECT_EQ(h.mission.counters().plans, attempts);
  EXPECT_EQ(h.mission.counters().stuck_backoffs, attempts);
  EXPECT_EQ(h.mission.counters().skipped_nodes, 1);
  EXPECT_TRUE(h.mission.nodes()[node].skipped);
  EXPECT_FALSE(h.mission.nodes()[node].visited);
  EXPECT_TRUE(hasEvent(h.mission, "unreachable (after 3 attempts): skipped"));
  // Each attempt: 10 s to notice, then up to backoff_s turning (the estimate never turns).
  EXPECT_NEAR(h.t, attempts * (h.config.mission.stuck_window_s + h.config.mission.backoff_s),
              attempts * 3 * kTick);
}

TEST(Mission, ALostEstimateStopsTheRobotToRelocalizeThenTheLegIsReplanned) {
  Harness h;
  h.decide();
  h.decide();
  ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  h.sd = 0.5;  // above lost_position_sd_m (0.35)
  EXPECT_FALSE(h.mission.trustsPose(h.now(nullptr).belief));
  VelocityCommand c = h.decide();
  EXPECT_EQ(h.mission.phase(), MissionPhase::kRelocalize);
  EXPECT_EQ(c.speed_m_s, 0.0);
  EXPECT_EQ(c.turn_rate_rad_s, h.config.mission.relocalize_turn_rate_rad_s);
  EXPECT_EQ(h.mission.counters().relocalizations, 1);
  EXPECT_TRUE(hasEvent(h.mission, "localization uncertain (spread 0.5 m): stopping to relocalize"));
  EXPECT_FALSE(h.mission.wantsFrame(h.t));
  // Not yet settled: 0.3 m is above 0.7 x 0.35 = 0.245 m.
  h.sd = 0.3;
  c = h.decide();
  EXPECT_EQ(h.mission.phase(), MissionPhase::kRelocalize);
  EXPECT_EQ(c.turn_rate_rad_s, h.config.mission.relocalize_turn_rate_rad_s);
  h.sd = 0.2;
  h.decide();
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  EXPECT_TRUE(hasEvent(h.mission, "relocalized after 0.2 s"));
  EXPECT_EQ(h.mission.counters().plans, 2);  // the same node, planned again from here
  EXPECT_EQ(h.mission.counters().relocalizations, 1);
  EXPECT_TRUE(h.mission.trustsPose(h.now(nullptr).belief));
  // Lost (whatever the spread), and never settling: carry on after relocalize_timeout_s.
  h.lost = true;
  h.sd = 0.01;
  h.decide();
  EXPECT_TRUE(hasEvent(h.mission, "localization lost (spread 0.01 m)"));
  for (int k = 0; k < 605 && h.mission.phase() == MissionPhase::kRelocalize; ++k) h.decide();
  EXPECT_TRUE(hasEvent(h.mission, "relocalization timed out after 60"));
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  EXPECT_EQ(h.mission.counters().relocalizations, 2);
  EXPECT_EQ(h.mission.counters().plans, 3);
}

TEST(Mission, AMarbleCountedCollectedThatIsSeenAgainIsFetchedAgain) {
  Harness h;
  const Point2 marble{2.0, 4.5};
  h.decide();
  // Seen twice on the way, then the collector fires near it: counted collected, though it was
  // not the goal.
  h.frame({marble});
  h.pose.theta += 0.2;
  h.frame({marble});
  h.pose = {marble.x, marble.y - 0.8, 0.0};
  h.collector();
  EXPECT_EQ(h.mission.counters().collector_triggers, 1);
  EXPECT_EQ(h.mission.counters().fetched_marbles, 0);
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kLookAround);
  // Seen fetch_min_observations + 1 = 3 more times: still there.
  h.frame({marble});
  h.frame({marble});
  EXPECT_FALSE(hasEvent(h.mission, "seen again"));
  h.frame({marble});
  EXPECT_TRUE(hasEvent(h.mission, "marble at (2, 4.5) seen again after it was counted collected"));
  h.lookAround();
  ASSERT_EQ(h.mission.phase(), MissionPhase::kFetchMarble);
  EXPECT_NEAR(h.goal().x, marble.x, 1e-6);
  EXPECT_NEAR(h.goal().y, marble.y, 1e-6);
  // Reached, so collected again: and the mission ends (no marble pending).
  h.followPath(MissionPhase::kFetchMarble);
  EXPECT_EQ(h.mission.counters().fetched_marbles, 1);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
}

TEST(Mission, ACollectedMarbleNotSeenAgainIsNotFetched) {
  Harness h;
  const Point2 marble{2.0, 4.5};
  h.decide();
  h.frame({marble});
  h.frame({marble});
  h.pose = {marble.x + 0.9, marble.y, kPi};  // touching: 0.25 + 0.5 + 0.15 m < reach
  h.collector();
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  h.frame({marble});
  h.frame({marble});  // two more sightings: fewer than 3
  h.lookAround();
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
  EXPECT_EQ(h.mission.counters().plans, 1);  // the collector does not end a leg to a node
  EXPECT_EQ(h.mission.counters().fetched_marbles, 0);
}

TEST(Mission, AvoidanceTakesOverOnlyForWhatTheMapDoesNotExplain) {
  Harness h(straightOnly(true));
  h.decide();
  ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  h.pose.theta = std::atan2(h.goal().y - h.pose.y, h.goal().x - h.pose.x);  // facing the node
  h.decide();
  EXPECT_EQ(h.mission.counters().avoidance_ticks, 0);  // the walls are mapped
  // An unmapped box 0.3 m ahead of the scanner.
  LaserScan scan = scanOn(h.grid, h.pose);
  for (int i = 90; i <= 110; ++i) scan.ranges[i] = 0.3;
  h.decideOn(scan);
  EXPECT_EQ(h.mission.counters().avoidance_ticks, 1);
  // A mapped marble there (seen twice, so pending) is masked: a target, not an obstacle.
  const Pose2 scanner = h.pose.compose(scan.mount);
  const Point2 marble{scanner.x + 0.8 * std::cos(h.pose.theta),
                      scanner.y + 0.8 * std::sin(h.pose.theta)};
  h.frame({marble});
  h.frame({marble});
  h.decideOn(scan);
  EXPECT_EQ(h.mission.counters().avoidance_ticks, 1);
}

// Facing 90 degrees left of the node the path follower turns on the spot (right); a box 0.3 m
// ahead of the scanner, which the map does not have, engages avoidance on that turn too unless
// mission.avoidance_on_spot_turns is false: then the turn is the follower's own.
TEST(Mission, ATurnOnTheSpotIsLeftAloneWhenAvoidanceOnSpotTurnsIsOff) {
  for (const bool on_spot_turns : {true, false}) {
    MissionSetup s = setup();
    s.mission.avoidance_on_spot_turns = on_spot_turns;
    Harness h(straightOnly(true), s);
    h.decide();
    ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    h.pose.theta = std::atan2(h.goal().y - h.pose.y, h.goal().x - h.pose.x) + kPi / 2;
    LaserScan scan = scanOn(h.grid, h.pose);
    for (int i = 90; i <= 110; ++i) scan.ranges[i] = 0.3;
    const VelocityCommand c = h.decideOn(scan);
    EXPECT_EQ(c.speed_m_s, 0.0) << on_spot_turns;
    EXPECT_EQ(h.mission.counters().avoidance_ticks, on_spot_turns ? 1 : 0);
    if (!on_spot_turns) {
      EXPECT_LT(c.turn_rate_rad_s, 0.0);  // towards the node, on the right
    }
  }
}

// The room's scan from the estimate with a disc (a marble, a cylinder) added: each beam ends at
// the nearer of the wall and the disc.
LaserScan scanWithDisc(const OccupancyGrid& grid, const Pose2& pose, Point2 centre, double radius) {
  return test_scans::scanOf(grid, pose, {{centre, radius}});
}

// A marble mapped 2 m ahead (seen twice: worth fetching). With mission.reject_unround_marbles,
// lidar returns of a marble there keep it; those of a red cylinder of radius 0.25 whose centre
// lies 0.25 m short of it (the detector, taking it for a marble of radius 0.5, put it beyond:
// its face is about the marble's radius from the mapped point) drop it after
// reject_unround_scans scans, with an event.
TEST(Mission, AMappedMarbleWhoseLidarReturnsAreNotRoundIsDropped) {
  for (const bool cylinder : {false, true}) {
    MissionSetup s = setup();
    s.mission.reject_unround_marbles = true;
    Harness h(straightOnly(), s);
    const Point2 marble{3.0, 1.0};
    h.frame({marble});
    h.frame({marble});
    ASSERT_EQ(h.marbles.marbles().size(), 1u);
    const Point2 mapped = h.marbles.marbles()[0].position;
    const LaserScan scan = cylinder
                               ? scanWithDisc(h.grid, h.pose, {mapped.x - 0.25, mapped.y}, 0.25)
                               : scanWithDisc(h.grid, h.pose, mapped, 0.5);
    for (int k = 0; k < s.mission.reject_unround_scans - 1; ++k) h.decideOn(scan);
    EXPECT_FALSE(h.mission.marbleRejected(0)) << cylinder;  // not yet
    for (int k = 0; k < 5; ++k) h.decideOn(scan);
    EXPECT_EQ(h.mission.marbleRejected(0), cylinder);
    EXPECT_EQ(h.mission.counters().marbles_rejected, cylinder ? 1 : 0);
    EXPECT_EQ(hasEvent(h.mission, "are not round on 10 scans in a row"), cylinder);
  }
}

// A marble mapped 0.85 m ahead of the scanner on the way to the node (pending, not the goal).
// What the lidar shows there: a marble's disc (radius 0.5, round), or a red cylinder of radius
// 0.1 m 0.45 m ahead (the detector put the marble it took it for behind it; too short an arc
// to judge). Avoidance masks every pending marble by default; with
// mission.mask_only_round_marbles only those the check found round, so it takes over for the
// cylinder, whose face is 0.35 m ahead, and not for the marble, whose face is too.
TEST(Mission, AvoidanceMasksOnlyMarblesFoundRoundWhenAsked) {
  for (const bool only_round : {false, true})
    for (const bool cylinder : {false, true}) {
      MissionSetup s = setup();
      s.mission.reject_unround_marbles = true;
      s.mission.mask_only_round_marbles = only_round;
      Harness h(straightOnly(true), s);
      h.decide();
      ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
      h.pose.theta = std::atan2(h.goal().y - h.pose.y, h.goal().x - h.pose.x);
      const Pose2 scanner = h.pose.compose(scanOn(h.grid, h.pose).mount);
      const auto ahead = [&](double d) {
        return Point2{scanner.x + d * std::cos(h.pose.theta),
                      scanner.y + d * std::sin(h.pose.theta)};
      };
      h.frame({ahead(0.85)});
      h.frame({ahead(0.85)});
      ASSERT_EQ(h.marbles.marbles().size(), 1u);
      const Point2 mapped = h.marbles.marbles()[0].position;
      const LaserScan scan = cylinder ? scanWithDisc(h.grid, h.pose, ahead(0.45), 0.1)
                                      : scanWithDisc(h.grid, h.pose, mapped, 0.5);
      h.decideOn(scan);
      EXPECT_EQ(h.mission.counters().avoidance_ticks, only_round && cylinder ? 1 : 0)
          << only_round << cylinder;
    }
}

// A robot that passes a red box (0.56 x 0.50 m, as the realistic world draws them) sees it from
// changing sides: the marble the detector took it for is mapped 2.5 m ahead, and the box stands
// before that place turned 0.7 rad off its diagonal on one scan in five (a face nearly square
// on: the returns lie along the marble's surface but fit no circle, which counts as round) and
// square to its diagonal on the others (a corner: the circle fitted is 0.24 m, not round). As
// in office_4 seed 1 and office_5 seed 5 of issue #19, where the robot drove into such red
// things, the count of unround scans in a row never reaches reject_unround_scans; and one round
// scan is enough to mask the box from avoidance.
struct RedBoxPass {
  MissionSetup s = setup();
  Harness h;
  Point2 direction, mapped;
  explicit RedBoxPass(MissionSetup with) : s(with), h(straightOnly(true), with) {
    h.decide();
    EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    const double heading = std::atan2(h.goal().y - h.pose.y, h.goal().x - h.pose.x);
    h.pose.theta = heading;
    direction = {std::cos(heading), std::sin(heading)};
    const Pose2 scanner = h.pose.compose(scanOn(h.grid, h.pose).mount);
    h.frame({{scanner.x + 2.5 * direction.x, scanner.y + 2.5 * direction.y}});
    h.frame({{scanner.x + 2.5 * direction.x, scanner.y + 2.5 * direction.y}});
    EXPECT_EQ(h.marbles.marbles().size(), 1u);
    mapped = h.marbles.marbles().at(0).position;
  }
  // The box (or, `box` false, a true marble at the mapped place), turned `turn_rad` off
  // square to the line of sight along its diagonal.
  LaserScan scan(bool box, double turn_rad) const {
    if (!box) return test_scans::scanOf(h.grid, h.pose, {{mapped, 0.5}});
    const double heading = std::atan2(direction.y, direction.x);
    const test_scans::Box red{{mapped.x - 0.2 * direction.x, mapped.y - 0.2 * direction.y},
                              0.28,
                              0.25,
                              heading + std::atan2(0.25, 0.28) + turn_rad};
    return test_scans::scanOf(h.grid, h.pose, {}, {red});
  }
  // `cycles` times: four scans of the corner, one of the face.
  void pass(bool box, int cycles) {
    for (int c = 0; c < cycles; ++c) {
      for (int k = 0; k < 4; ++k) h.decideOn(scan(box, 0.0));
      h.decideOn(scan(box, 0.7));
    }
  }
};

// mission.round_fit_max_rms_m: round means a close fit on two scans, and on more scans than not
// round; the box's face fits no circle, so it is not judged round and when the robot comes
// close (its face 0.35 m ahead) avoidance takes over. A true marble's returns fit exactly and it
// stays masked.
TEST(Mission, ARedBoxRoundNowAndThenIsNotMaskedWhenRoundNeedsACloseFit) {
  for (const double max_rms : {0.0, 0.02})
    for (const bool box : {false, true}) {
      MissionSetup s = setup();
      s.mission.reject_unround_marbles = true;
      s.mission.mask_only_round_marbles = true;
      s.mission.round_fit_max_rms_m = max_rms;
      RedBoxPass p(s);
      p.pass(box, 2);
      const Pose2 scanner = p.h.pose.compose(scanOn(p.h.grid, p.h.pose).mount);
      const double closer = distance(Point2{scanner.x, scanner.y}, p.mapped) - 0.85;
      p.h.pose.x += closer * p.direction.x;
      p.h.pose.y += closer * p.direction.y;
      p.h.decideOn(p.scan(box, 0.0));
      EXPECT_FALSE(p.h.mission.marbleRejected(0));
      EXPECT_EQ(p.h.mission.counters().avoidance_ticks, max_rms > 0.0 && box ? 1 : 0)
          << max_rms << box;
    }
}

// mission.reject_unround_leak: a round scan takes one off the count instead of starting it over,
// so the box, unround on four scans in five, is dropped on the third cycle (4 up and 1 down a
// cycle: 10 is reached on its fourth unround scan); a true marble never is.
TEST(Mission, ARedBoxRoundNowAndThenIsDroppedWhenRoundScansOnlyLeak) {
  for (const bool leak : {false, true})
    for (const bool box : {false, true}) {
      MissionSetup s = setup();
      s.mission.reject_unround_marbles = true;
      s.mission.reject_unround_leak = leak;
      RedBoxPass p(s);
      p.pass(box, 2);
      EXPECT_FALSE(p.h.mission.marbleRejected(0)) << leak << box;  // 7 at most
      p.pass(box, 1);
      EXPECT_EQ(p.h.mission.marbleRejected(0), leak && box) << leak << box;
      p.pass(box, 4);
      EXPECT_EQ(p.h.mission.marbleRejected(0), leak && box) << leak << box;
    }
}

// mission.round_fit_max_rms_m and an arc too short to tell a radius by (under 0.45 m): a red
// cylinder of radius 0.2 m whose face stands where the marble's would shows an arc of 0.32 m
// that a circle of 0.2 m fits exactly, which is no verdict (a true marble's short arc fits 0.3 m
// now and then under the lidar's noise). The same returns made ragged, 4 cm short and long on
// alternate beams (a red box's corner or clutter under noise, as in office_4 seed 2 of issue
// #19), fit 0.13 m loosely (RMS 0.037 m), which still says not round. Without the key both are
// not round and dropped after reject_unround_scans scans.
TEST(Mission, AShortArcOfAnotherRadiusIsNoVerdictOnlyWhenACircleFitsItClosely) {
  for (const double max_rms : {0.0, 0.02})
    for (const bool ragged : {false, true}) {
      MissionSetup s = setup();
      s.mission.reject_unround_marbles = true;
      s.mission.round_fit_max_rms_m = max_rms;
      Harness h(straightOnly(), s);
      h.frame({{3.0, 1.0}});
      h.frame({{3.0, 1.0}});
      ASSERT_EQ(h.marbles.marbles().size(), 1u);
      const Point2 mapped = h.marbles.marbles()[0].position;
      const Pose2 scanner = h.pose.compose(scanOn(h.grid, h.pose).mount);
      const double heading = std::atan2(mapped.y - scanner.y, mapped.x - scanner.x);
      const double radius = 0.2, short_of_mapped = s.vision.marble_radius_m - radius;
      const Point2 centre{mapped.x - short_of_mapped * std::cos(heading),
                          mapped.y - short_of_mapped * std::sin(heading)};
      LaserScan scan = test_scans::scanOf(h.grid, h.pose, {{centre, radius}});
      if (ragged)
        for (std::size_t k = 0; k < scan.ranges.size(); ++k)
          scan.ranges[k] += k % 2 == 0 ? 0.04 : -0.04;
      for (int k = 0; k < s.mission.reject_unround_scans + 5; ++k) h.decideOn(scan);
      EXPECT_EQ(h.mission.marbleRejected(0), ragged || max_rms == 0.0) << max_rms << ragged;
    }
}

// A red box taken for a marble (as RedBoxPass draws it, seen at a corner: not round) or a true
// marble, fetched: seen from 2 m on three scans (too few to drop the box), then from the scanner
// 0.925 m short of the mapped place (the box's corner, 0.575 m short of it, 0.35 m ahead). How
// many decisions avoidance took over on that last scan.
int avoidanceNearAFetchedGoal(const MissionSetup& s, bool box) {
  Harness h(straightOnly(true), s);
  const Point2 seen{6.5, 4.5};
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  h.frame({seen});
  h.pose.theta += 0.3;
  h.frame({seen});
  EXPECT_EQ(h.marbles.marbles().size(), 1u);
  const Point2 mapped = h.marbles.marbles().at(0).position;
  const double heading = std::atan2(mapped.y - h.pose.y, mapped.x - h.pose.x);
  // The lidar sees what stands at the mapped place: the marble, or the box turned with its
  // corner to where the robot comes from.
  const auto scan = [&] {
    if (!box) return test_scans::scanOf(h.grid, h.pose, {{mapped, 0.5}});
    const test_scans::Box red{
        {mapped.x - 0.2 * std::cos(heading), mapped.y - 0.2 * std::sin(heading)},
        0.28,
        0.25,
        heading + std::atan2(0.25, 0.28)};
    return test_scans::scanOf(h.grid, h.pose, {}, {red});
  };
  while (h.mission.phase() == MissionPhase::kLookAround) {
    h.pose.theta = normalizeAngle(h.pose.theta + 0.4);
    h.decideOn(scan());
  }
  EXPECT_EQ(h.mission.phase(), MissionPhase::kFetchMarble);
  const auto short_of_mapped = [&](double d) {
    return Pose2{mapped.x - d * std::cos(heading), mapped.y - d * std::sin(heading), heading};
  };
  h.pose = short_of_mapped(2.0);
  for (int k = 0; k < 3; ++k) h.decideOn(scan());
  EXPECT_FALSE(h.mission.marbleRejected(0));
  const int before = h.mission.counters().avoidance_ticks;
  h.pose = short_of_mapped(1.025);  // the centre; the scanner is 0.1 m ahead of it
  h.decideOn(scan());
  return h.mission.counters().avoidance_ticks - before;
}

MissionSetup fetchedGoalSetup() {
  MissionSetup s = setup();
  s.mission.reject_unround_marbles = true;
  s.mission.mask_only_round_marbles = true;
  s.mission.round_fit_max_rms_m = 0.02;
  s.mission.reject_unround_scans = 100;  // doubted, not dropped
  return s;
}

// mission.unmask_doubted_goal: the box, not round on the three scans from 2 m, is doubted; when
// the robot comes close avoidance takes over with the key, where the goal used to be masked and
// driven into (office_4 seed 1 of issue #19, a red drum). A true marble fetched is not doubted
// and stays masked.
TEST(Mission, AGoalMarbleWhoseReturnsAreNotRoundIsAvoidedWhenAsked) {
  for (const bool unmask : {false, true})
    for (const bool box : {false, true}) {
      MissionSetup s = fetchedGoalSetup();
      s.mission.unmask_doubted_goal = unmask;
      EXPECT_EQ(avoidanceNearAFetchedGoal(s, box), unmask && box ? 1 : 0) << unmask << box;
    }
}

// mission.goal_round_proof_within_m: within 1.2 m of the goal it is masked only when its returns
// were judged round (two close fits, more than not round). The box never was, so avoidance
// takes over there even with unmask_doubted_goal off (office_6 seed 4 of issue #19 drove into a
// red box fetched as a marble); the true marble's three exact arcs from 2 m were, and it stays
// masked. With the key at 0.5 m (the robot farther than that) nothing changes.
TEST(Mission, NearTheGoalMarbleOnlyReturnsJudgedRoundKeepItMasked) {
  for (const double within : {0.0, 0.5, 1.2})
    for (const bool box : {false, true}) {
      MissionSetup s = fetchedGoalSetup();
      s.mission.goal_round_proof_within_m = within;
      EXPECT_EQ(avoidanceNearAFetchedGoal(s, box), within > 1.0 && box ? 1 : 0) << within << box;
    }
}

// A marble mapped at `at` (by default (3, 1), 1.9 m ahead of the scanner), seen twice (worth
// fetching), under the marble check (mission.reject_unround_marbles) and
// mission.see_through_search_m `search_m` for `scans` decisions on the scan
// `scan_of(grid, pose, mapped)` casts; whether it was dropped.
template <class ScanOf>
bool droppedAfter(int scans, ScanOf scan_of, Point2 at = {3.0, 1.0}, double search_m = 0.0) {
  MissionSetup s = setup();
  s.mission.reject_unround_marbles = true;
  s.mission.see_through_search_m = search_m;
  Harness h(straightOnly(), s);
  h.frame({at});
  h.frame({at});
  EXPECT_EQ(h.marbles.marbles().size(), 1u);
  const LaserScan scan = scan_of(h.grid, h.pose, h.marbles.marbles().at(0).position);
  for (int k = 0; k < scans; ++k) h.decideOn(scan);
  EXPECT_EQ(h.mission.counters().marbles_rejected, h.mission.marbleRejected(0) ? 1 : 0);
  return h.mission.marbleRejected(0);
}

// The marble map's position can be 0.3 m off (a few camera sightings): a marble whose returns
// lie on a circle of its radius 0.2 m from where it was mapped is still round (checked against
// its mapped position alone, hardly any return lay within 0.1 m of that surface).
TEST(Mission, AMarbleMappedSomewhatOffItsPlaceIsStillRound) {
  const int scans = 3 * setup().mission.reject_unround_scans;
  EXPECT_FALSE(droppedAfter(scans, [](const OccupancyGrid& grid, const Pose2& pose, Point2 at) {
    return scanWithDisc(grid, pose, {at.x + 0.2, at.y + 0.1}, 0.5);
  }));
  // 0.38 m off, across the line of sight (office_8 seed 4 of issue #19's runs): the beams
  // through the mapped point's disc pass beside the marble, yet its returns' own circle says
  // where it is.
  EXPECT_FALSE(droppedAfter(scans, [](const OccupancyGrid& grid, const Pose2& pose, Point2 at) {
    return scanWithDisc(grid, pose, {at.x + 0.1, at.y + 0.37}, 0.5);
  }));
}

// A small red cylinder (radius 0.1 m, its face 0.5 m short of where it was mapped, as the
// detector places a marble of radius 0.5 m behind what it saw) shows too short an arc to judge;
// the beams beside it pass through where the marble would be, so it is dropped. A true marble
// mostly hidden behind a person (radius 0.3 m, 1 m in front of it) shows a sliver too, and the
// beams beside the person end on the marble: it stays.
TEST(Mission, AMarbleTheLidarSeesThroughIsDroppedAndAHiddenOneIsNot) {
  const int scans = 2 * setup().mission.reject_unround_scans;
  EXPECT_TRUE(droppedAfter(scans, [](const OccupancyGrid& grid, const Pose2& pose, Point2 at) {
    return scanWithDisc(grid, pose, {at.x - 0.4, at.y}, 0.1);
  }));
  EXPECT_FALSE(droppedAfter(scans, [](const OccupancyGrid& grid, const Pose2& pose, Point2 at) {
    return test_scans::scanOf(grid, pose, {{at, 0.5}, {{at.x - 1.0, at.y + 0.05}, 0.3}});
  }));
}

// mission.see_through_search_m: a red cylinder of radius 0.15 m mapped as a marble 0.32 m from
// its centre when the robot is 0.65 m from the mapped place (office_3 seed 4 of issue #19's
// runs) is dropped only with the search: its arc is too short for the circle check, and the
// check does not look from within 0.8 m. A true marble 0.3 or 0.45 m from its mapped place,
// there or 1.9 m ahead, stays.
TEST(Mission, ASmallCylinderMappedCloseByIsDroppedWhenNoMarblePlaceFits) {
  const int scans = 2 * setup().mission.reject_unround_scans;
  const Point2 close{1.75, 1.0};
  const auto cylinder = [](const OccupancyGrid& grid, const Pose2& pose, Point2 at) {
    return scanWithDisc(grid, pose, {at.x + 0.25, at.y + 0.2}, 0.15);
  };
  EXPECT_FALSE(droppedAfter(scans, cylinder, close, 0.0));
  EXPECT_TRUE(droppedAfter(scans, cylinder, close, 0.5));
  for (const Point2 at : {close, Point2{3.0, 1.0}})
    for (const Point2 off : {Point2{0.3, 0.0}, Point2{0.0, 0.45}})
      EXPECT_FALSE(droppedAfter(
          scans,
          [off](const OccupancyGrid& grid, const Pose2& pose, Point2 mapped) {
            return scanWithDisc(grid, pose, {mapped.x + off.x, mapped.y + off.y}, 0.5);
          },
          at, 0.5))
          << at.x << " " << off.x << ", " << off.y;
}

// ---- issue #18's strategies ----

MissionSetup setupWith(void (*change)(MissionConfig&)) {
  MissionSetup s = setup();
  change(s.mission);
  return s;
}

TEST(Mission, WithTheMarblesKnownTheLastCollectorReportEndsTheMission) {
  MissionSetup s = setup();
  s.known_marbles = 2;
  Harness h(straightOnly(), s);
  h.decide();
  h.collector();
  EXPECT_FALSE(h.mission.finished());
  h.collector();
  EXPECT_TRUE(h.mission.finished());
  EXPECT_TRUE(hasEvent(h.mission, "all 2 marbles the robot was told of collected"));
  EXPECT_FALSE(h.mission.nodes()[h.mission.routeOrder()[0]].visited);  // the route was not done
}

TEST(Mission, TheMarblesCountIsOnlyToldWhenTheConfigSaysSo) {
  Config config;
  config.marbles.count = 7;
  EXPECT_EQ(missionSetupFromConfig(config).known_marbles, 0);
  config.mission.marbles_known = true;
  EXPECT_EQ(missionSetupFromConfig(config).known_marbles, 7);
}

// Frames every 10 degrees from the start (1, 1) over its quarter (-20 to 110 deg) and from the
// opposite corner (7, 5) over its own (160 to 290 deg): with a 25-deg half field (30 less the
// 5-deg margin) and 8 m of range, a marble's whole width is in some frame at every place of the
// 8 x 6 m room but slivers (under 0.25 m^2 per 5-deg bin, too small to turn for). A place
// within 1.2 m of a camera is never in its frame whole (0.5 m marbles), hence two corners.
void seeTheRoomFromTheStart(Harness& h) {
  const Pose2 start = h.pose;
  for (const auto& [x, y, from_deg] : {std::tuple{1.0, 1.0, -20.0}, std::tuple{7.0, 5.0, 160.0}})
    for (double a = 0.0; a <= 130.0; a += 10.0) {
      h.pose = {x, y, degToRad(from_deg + a)};
      h.frame({});
    }
  h.pose = {start.x, start.y, 0.0};
}

TEST(Mission, ANodeWhoseViewWasAllSeenIsPassedOver) {
  Harness h(straightOnly(), setupWith([](MissionConfig& m) { m.skip_seen_nodes = true; }));
  seeTheRoomFromTheStart(h);
  h.decide();
  EXPECT_TRUE(h.mission.finished());
  EXPECT_EQ(h.mission.counters().plans, 0);
  EXPECT_EQ(h.mission.counters().nodes_passed, 1);
  EXPECT_TRUE(h.mission.nodes()[h.mission.routeOrder()[0]].passed);
  EXPECT_TRUE(hasEvent(h.mission, "everything in its view already seen: passed over"));
}

TEST(Mission, WithoutFramesTheNodeIsStillVisited) {
  Harness h(straightOnly(), setupWith([](MissionConfig& m) { m.skip_seen_nodes = true; }));
  h.decide();
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
  EXPECT_EQ(h.mission.counters().nodes_passed, 0);
}

// Turns the estimate by step_rad per decision the way the mission commands, with a camera
// frame each decision, while the look-around lasts; returns the total turn (rad).
double viewTurn(Harness& h, double step_rad = 0.2) {
  double turned = 0.0;
  for (int k = 0; k < 1000 && h.mission.phase() == MissionPhase::kLookAround; ++k) {
    h.frame({});
    const VelocityCommand c = h.decide();
    if (h.mission.phase() != MissionPhase::kLookAround) break;
    EXPECT_EQ(c.speed_m_s, 0.0);
    EXPECT_EQ(std::abs(c.turn_rate_rad_s), h.config.mission.look_turn_rate_rad_s);
    h.pose.theta = normalizeAngle(h.pose.theta + std::copysign(step_rad, c.turn_rate_rad_s));
    turned += step_rad;
  }
  return turned;
}

TEST(Mission, AtANodeWhoseViewWasSeenThereIsNoTurn) {
  Harness h(straightOnly(), setupWith([](MissionConfig& m) { m.view_turns = true; }));
  seeTheRoomFromTheStart(h);
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
  EXPECT_EQ(h.mission.counters().view_turns_skipped, 1);
  EXPECT_TRUE(h.mission.nodes()[h.mission.routeOrder()[0]].visited);
}

TEST(Mission, AtANodeNothingSeenNeedsAWholeTurnLessTheCameraField) {
  Harness h(straightOnly(), setupWith([](MissionConfig& m) { m.view_turns = true; }));
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kLookAround);
  // 360 deg less the field narrowed by its margins (50 deg): 310 deg, in 0.2 rad steps; the
  // old look-around turns 320.
  const double turned = viewTurn(h);
  EXPECT_GE(turned, degToRad(300.0));
  EXPECT_LE(turned, degToRad(310.0) + 0.2);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
}

TEST(Mission, AtANodeHalfSeenTheTurnCoversOnlyTheRest) {
  Harness h(straightOnly(), setupWith([](MissionConfig& m) { m.view_turns = true; }));
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kLookAround);
  // Frames from the node itself over the half of the turn to the left of the heading.
  const double start = h.pose.theta;
  for (double a = 0.0; a <= kPi; a += kPi / 8) {
    h.pose.theta = normalizeAngle(start + a);
    h.frame({});
  }
  h.pose.theta = start;
  const double turned = viewTurn(h);
  EXPECT_GT(turned, degToRad(100.0));
  EXPECT_LT(turned, degToRad(170.0));
  EXPECT_EQ(h.mission.phase(), MissionPhase::kDone);
}

TEST(Mission, AMarbleMappedBesideTheLegIsFetchedAtOnceAndOneBeyondTheNodeAfterIt) {
  MissionSetup s = setupWith([](MissionConfig& m) { m.fetch_on_the_way = true; });
  {
    Harness h(straightOnly(), s);
    h.decide();
    ASSERT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    const Point2 beside{2.0, 1.6};
    h.frame({beside});
    h.frame({beside});
    // The goal changes mid-leg: the robot stops for switch_settle_s (1 s: 10 decisions, give or
    // take the one that decides), then plans the leg to the marble.
    int stopped = 0;
    while (h.mission.phase() == MissionPhase::kDriveToNode && stopped < 50) {
      const VelocityCommand c = h.decide();
      if (h.mission.phase() != MissionPhase::kDriveToNode) break;
      EXPECT_EQ(c.speed_m_s, 0.0);
      EXPECT_EQ(c.turn_rate_rad_s, 0.0);
      ++stopped;
    }
    EXPECT_NEAR(stopped, h.config.mission.switch_settle_s / kTick, 1.0);
    ASSERT_EQ(h.mission.phase(), MissionPhase::kFetchMarble);
    EXPECT_NEAR(h.goal().x, beside.x, 0.05);
    EXPECT_TRUE(hasEvent(h.mission, "mapped on the way: fetching it before node"));
    h.followPath(MissionPhase::kFetchMarble);
    EXPECT_EQ(h.mission.counters().fetched_on_the_way, 1);
    EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);  // back to the node
  }
  {
    Harness h(straightOnly(), s);
    h.decide();
    const Point2 node = h.goal();
    const Point2 beyond{node.x + 2.5, node.y + 1.5};
    h.frame({beyond});
    h.frame({beyond});
    h.decide();
    EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    h.followPath(MissionPhase::kDriveToNode);
    h.lookAround();
    ASSERT_EQ(h.mission.phase(), MissionPhase::kFetchMarble);  // the route done: now
    EXPECT_NEAR(h.goal().x, beyond.x, 0.05);
  }
}

TEST(Mission, WhenTheRouteIsDoneAMarbleSeenOnceIsFetchedToo) {
  Harness h(straightOnly(),
            setupWith([](MissionConfig& m) { m.fetch_min_observations_at_end = 1; }));
  const Point2 once{6.5, 1.5};
  h.decide();
  h.followPath(MissionPhase::kDriveToNode);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kLookAround);
  h.frame({once});
  h.lookAround();
  ASSERT_EQ(h.mission.phase(), MissionPhase::kFetchMarble);
  EXPECT_NEAR(h.goal().x, once.x, 1e-6);
  EXPECT_NEAR(h.goal().y, once.y, 1e-6);
}

// The lidar sees 270 degrees: waiting for a blockage behind it, the robot turns on the spot until
// the blockage is in view (the beams through it tell whether it cleared), then stands.
TEST(Mission, WaitingForABlockageBehindItTheRobotTurnsToIt) {
  Harness h;
  LaserScan ring = scanOn(h.grid, h.pose);
  for (double& r : ring.ranges) r = 1.0;
  for (int k = 0; h.mission.phase() != MissionPhase::kWaitForPassage && k < 100; ++k)
    h.decideOn(ring);
  ASSERT_EQ(h.mission.phase(), MissionPhase::kWaitForPassage);
  ASSERT_EQ(h.mission.blockedPassages().size(), 1u);
  const PassageRecord p = h.mission.blockedPassages()[0];
  const Point2 m{(p.a.x + p.b.x) / 2, (p.a.y + p.b.y) / 2};
  // From here on what blocks the way is a drum on the blockage: still there, seen where in view.
  const auto drum = [&h, m] { return scanWithDisc(h.grid, h.pose, m, 0.5); };
  const double towards = std::atan2(m.y - h.pose.y, m.x - h.pose.x);
  h.pose.theta = normalizeAngle(towards - (kPi - 0.3));  // it lies 0.3 rad left of behind
  VelocityCommand c = h.decideOn(drum());
  EXPECT_EQ(c.speed_m_s, 0.0);
  EXPECT_DOUBLE_EQ(c.turn_rate_rad_s, h.config.mission.look_turn_rate_rad_s);  // to the left
  h.pose.theta = normalizeAngle(towards + (kPi - 0.3));                        // 0.3 rad right
  c = h.decideOn(drum());
  EXPECT_DOUBLE_EQ(c.turn_rate_rad_s, -h.config.mission.look_turn_rate_rad_s);
  h.pose.theta = normalizeAngle(towards + 1.0);  // in view
  c = h.decideOn(drum());
  EXPECT_EQ(c.speed_m_s, 0.0);
  EXPECT_EQ(c.turn_rate_rad_s, 0.0);
  EXPECT_EQ(h.mission.phase(), MissionPhase::kWaitForPassage);
}

// mission.near_wall_margin_m: with the estimate closer than the robot's radius + the margin to a
// wall, the follower's command is slowed to near_wall_speed_m_s and its turn rate with it (the
// same arc); away from walls, and with the key off, the speed is the follower's own.
TEST(Mission, NearAWallTheCommandIsSlowedOnTheSameArc) {
  const auto fastest = [](double margin, Pose2 start) {
    MissionSetup s = setup();
    s.mission.near_wall_margin_m = margin;
    Harness h(straightOnly(), s, start);
    h.decide();  // the first decision starts the route
    for (int k = 0; k < 100 && h.mission.phase() != MissionPhase::kDriveToNode; ++k) h.decide();
    EXPECT_EQ(h.mission.phase(), MissionPhase::kDriveToNode);
    if (!h.mission.currentPath() || h.mission.currentPath()->size() < 2) {
      ADD_FAILURE() << "no leg to drive";
      return VelocityCommand{};
    }
    const std::vector<Point2> path = *h.mission.currentPath();  // facing along its first leg
    h.pose.theta = std::atan2(path[1].y - path[0].y, path[1].x - path[0].x);
    VelocityCommand best;
    for (int k = 0; k < 5; ++k) {
      const VelocityCommand c = h.decide();
      if (c.speed_m_s > best.speed_m_s) best = c;
    }
    return best;
  };
  // The start (1, 1) is 1 m from the room's walls: within 0.25 + 0.8 of one, not 0.25 + 0.7.
  const Pose2 start{1.0, 1.0, 0.0};
  const VelocityCommand free = fastest(0.0, start);
  ASSERT_GT(free.speed_m_s, 0.5);
  const VelocityCommand slowed = fastest(0.8, start);
  EXPECT_NEAR(slowed.speed_m_s, setup().mission.near_wall_speed_m_s, 1e-9);
  EXPECT_NEAR(slowed.turn_rate_rad_s / slowed.speed_m_s, free.turn_rate_rad_s / free.speed_m_s,
              1e-6);                                                  // the same arc
  EXPECT_NEAR(fastest(0.7, start).speed_m_s, free.speed_m_s, 1e-12);  // not slowed
}

}  // namespace
}  // namespace marblebot
