#include "marblebot/control/path_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <queue>

#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

TEST(PathFollower, CrossTrackErrorIsTheDistanceToThePolyline) {
  PathFollower f(ControlConfig{}, RobotConfig{});
  f.setPath({{0, 0}, {4, 0}, {4, 3}});
  EXPECT_DOUBLE_EQ(f.crossTrackError({2, 1}), 1.0);   // above the first segment
  EXPECT_DOUBLE_EQ(f.crossTrackError({5, 2}), 1.0);   // right of the second
  EXPECT_DOUBLE_EQ(f.crossTrackError({-3, 4}), 5.0);  // beyond the start: 3-4-5
  EXPECT_DOUBLE_EQ(f.crossTrackError({4, 0}), 0.0);
}

TEST(PathFollower, RejectsBadInput) {
  ControlConfig bad;
  bad.max_speed_m_s = 0;
  EXPECT_THROW(PathFollower(bad, RobotConfig{}), InputError);
  PathFollower f(ControlConfig{}, RobotConfig{});
  EXPECT_THROW(f.setPath({}), InputError);
  EXPECT_THROW(f.setPath({{0, NAN}}), InputError);
  EXPECT_THROW(f.setPath({{0, 0}, {1, 0}}, {0.2}), InputError);  // one room per point
  EXPECT_THROW(f.setPath({{0, 0}, {1, 0}}, {0.2, -0.1}), InputError);
  EXPECT_EQ(f.status(), FollowerStatus::kIdle);
  EXPECT_DOUBLE_EQ(f.command({0, 0, 0}).speed_m_s, 0.0);
}

// With an ideal unicycle (the command applied exactly; independent of the motors) the follower
// converges onto a straight path from 0.4 m off it, turns a corner and stops at the goal.
TEST(PathFollower, IdealUnicycleConvergesAndArrives) {
  PathFollower f(ControlConfig{}, RobotConfig{});
  f.setPath({{0, 0}, {6, 0}, {6, 4}});
  Pose2 pose{0, 0.4, 0};
  double late_error = 0;
  int steps = 0;
  for (; steps < 6000 && f.status() == FollowerStatus::kFollowing; ++steps) {
    const VelocityCommand c = f.command(pose);
    EXPECT_LE(std::abs(c.speed_m_s), RobotConfig{}.max_speed_m_s);
    EXPECT_LE(std::abs(c.turn_rate_rad_s), RobotConfig{}.max_turn_rate_rad_s + 1e-12);
    const double dt = 0.01;
    pose.x += c.speed_m_s * std::cos(pose.theta) * dt;
    pose.y += c.speed_m_s * std::sin(pose.theta) * dt;
    pose.theta = normalizeAngle(pose.theta + c.turn_rate_rad_s * dt);
    if (pose.x > 3 && pose.x < 5)
      late_error = std::max(late_error, f.crossTrackError({pose.x, pose.y}));
  }
  EXPECT_EQ(f.status(), FollowerStatus::kArrived);
  EXPECT_LT(late_error, 0.03);
  EXPECT_LT(distance(Point2{pose.x, pose.y}, Point2{6, 4}), ControlConfig{}.goal_tolerance_m);
}

// Drives an ideal unicycle (the command applied exactly) along `path` from its start; returns how
// close (m) the robot's centre came to `wall_corner`.
double closestApproach(const std::vector<Point2>& path, Point2 wall_corner) {
  PathFollower f(ControlConfig{}, RobotConfig{});
  f.setPath(path);
  const double start_heading = std::atan2(path[1].y - path[0].y, path[1].x - path[0].x);
  Pose2 pose{path[0].x, path[0].y, start_heading};
  double closest = INFINITY;
  for (int step = 0; step < 20000 && f.status() == FollowerStatus::kFollowing; ++step) {
    const VelocityCommand c = f.command(pose);
    const double dt = 0.01;
    pose.x += c.speed_m_s * std::cos(pose.theta) * dt;
    pose.y += c.speed_m_s * std::sin(pose.theta) * dt;
    pose.theta = normalizeAngle(pose.theta + c.turn_rate_rad_s * dt);
    closest = std::min(closest, distance(Point2{pose.x, pose.y}, wall_corner));
  }
  EXPECT_EQ(f.status(), FollowerStatus::kArrived);
  return closest;
}

// A taut path around a wall corner keeps exactly the clearance (robot radius + margin, 0.30 m)
// from it: as one right-angle vertex whose legs both pass at the clearance, or as an arc of
// small-angle vertices around it (a grid planner's path). Pure pursuit cuts inside a turn by a good
// part of its look-ahead (0.3 m and more), i.e. into the wall; the follower must slow for the whole
// turn (not for each small vertex on its own) and hold its look-ahead point at the turn, so that
// the robot's disc (radius 0.25 m) never reaches the corner. Independent truth: the geometry of the
// two paths.
TEST(PathFollower, ARightAngleTurnRoundAWallCornerKeepsTheRobotOffTheCorner) {
  const double clearance = RobotConfig{}.radius_m + RoomsConfig{}.clearance_margin_m;
  std::vector<Point2> arc{{0, 0}, {4, 0}};
  for (int k = 1; k <= 6; ++k) {  // 15 deg per vertex around the wall corner (4, clearance)
    const double a = -kPi / 2 + k * kPi / 12;
    arc.push_back({4 + clearance * std::cos(a), clearance + clearance * std::sin(a)});
  }
  arc.push_back({4 + clearance, 4.0});
  const double by_arc = closestApproach(arc, {4.0, clearance});
  // One vertex at (4 + clearance, 0): both legs pass the wall corner at exactly the clearance.
  const double by_vertex =
      closestApproach({{0, 0}, {4 + clearance, 0}, {4 + clearance, 4}}, {4.0, clearance});
  EXPECT_GT(by_arc, RobotConfig{}.radius_m + 0.01) << "the turn in small vertices";
  EXPECT_GT(by_vertex, RobotConfig{}.radius_m + 0.01) << "the turn in one vertex";
}

// ---- corners in the simulator: the robot's motors lag its commands ----

// A 10 m x 10 m room of 0.05 m cells, split at y = 5 by a wall 0.1 m thick with a door
// `door_width_m` wide centred on x = 5.
OccupancyGrid roomWithDoor(double door_width_m) {
  const double res = 0.05;
  OccupancyGrid grid(200, 200, res, {0.0, 0.0}, CellState::kOccupied);
  for (int row = 2; row < 198; ++row)
    for (int col = 2; col < 198; ++col) {
      const Point2 c = grid.cellCentre({col, row});
      const double x = c.x, y = c.y;
      const bool in_wall = y > 4.95 && y < 5.05 && std::abs(x - 5.0) > door_width_m / 2;
      if (!in_wall) grid.set({col, row}, CellState::kFree);
    }
  return grid;
}

struct DriveResult {
  double largest_cross_track_m = 0.0;  // of the robot's centre from the path
  double easternmost_m = -INFINITY;    // the largest x of the robot's centre
  int collisions = 0;
  bool arrived = false;
};

// Follows `path` in the simulator (motors and all), the follower steering on ground truth, from
// `start` (default: the path's start, heading along its first leg), with `room` (the clearance
// beyond the robot's radius at each vertex, for control.narrow_room_m; empty: none).
DriveResult driveInSimulator(const OccupancyGrid& grid, const std::vector<Point2>& path,
                             const ControlConfig& control, std::optional<Pose2> start = {},
                             const std::vector<double>& room = {}) {
  Config config;
  config.marbles.count = 0;
  config.control = control;
  const double heading = std::atan2(path[1].y - path[0].y, path[1].x - path[0].x);
  Simulator sim(grid, config, start.value_or(Pose2{path[0].x, path[0].y, heading}));
  PathFollower follower(config.control, config.robot);
  follower.setPath(path, room);
  DriveResult result;
  VelocityCommand cmd;
  for (int tick = 0; tick < 6000 && follower.status() == FollowerStatus::kFollowing; ++tick) {
    sim.step(cmd);
    const Pose2 truth = sim.truePose();
    result.largest_cross_track_m =
        std::max(result.largest_cross_track_m, follower.crossTrackError({truth.x, truth.y}));
    result.easternmost_m = std::max(result.easternmost_m, truth.x);
    cmd = follower.command(truth);
  }
  result.collisions = sim.collisionCount();
  result.arrived = follower.status() == FollowerStatus::kArrived;
  return result;
}

// A path into a door 0.8 m wide that turns by 34 degrees at a vertex just short of the door
// (the office_2 seed 3 collision of issue #19, moved into a plain room): the turn is larger than
// turn_in_place_rad, so the robot stops there and turns on the spot. By the linear corner rule it
// may arrive at 0.68 m/s and, its motors lagging the stop, runs on past the vertex by 5 cm; with
// control.slow_for_spot_turns it arrives at corner_speed_m_s and stays within 3 cm of the path.
// Independent truth: the simulator's ground truth against the path's geometry.
TEST(PathFollowerCorners, ACornerTurnedOnTheSpotIsApproachedSlowlyEnoughNotToOvershoot) {
  const OccupancyGrid grid = roomWithDoor(0.8);
  const std::vector<Point2> path{{2.8, 1.58}, {5.0, 4.9}, {5.0, 8.0}};
  ControlConfig control;
  ASSERT_GT(kPi / 2 - std::atan2(3.32, 2.2), control.turn_in_place_rad);  // turns on the spot
  const DriveResult linear = driveInSimulator(grid, path, control);
  control.slow_for_spot_turns = true;
  const DriveResult slowed = driveInSimulator(grid, path, control);
  EXPECT_TRUE(linear.arrived);
  EXPECT_TRUE(slowed.arrived);
  EXPECT_GE(linear.largest_cross_track_m, 0.045) << "the linear rule's overshoot";
  EXPECT_LE(slowed.largest_cross_track_m, 0.03);
  EXPECT_EQ(slowed.collisions, 0);
}

// A planner's path rounding a furniture corner in small vertices, each turn under 0.4 rad but
// 45 degrees within the look-ahead (office_10's collision of issue #19, moved into an empty
// room): the look-ahead point waits at each vertex in turn and comes within centimetres of the
// robot, where pure pursuit's curvature 2 sin(alpha) / chord asks for the largest turn rate.
// The robot swerves and leaves the path by 9 cm; with control.min_pursuit_chord_m 0.3 (the
// shortest look-ahead) the arc is computed as if the point were 0.3 m away and the robot stays
// within 6 cm. Independent truth: the simulator's ground truth against the path's geometry.
TEST(PathFollowerCorners, AChordFloorKeepsTheRobotFromSwervingAtHeldVertices) {
  const OccupancyGrid room = roomWithDoor(10.0);  // no wall left across it
  const std::vector<Point2> path{{3.77, 4.91}, {4.97, 3.23}, {5.07, 3.13},
                                 {5.28, 3.03}, {5.88, 2.93}, {6.57, 2.93}};
  ControlConfig control;
  const DriveResult near_point = driveInSimulator(room, path, control);
  control.min_pursuit_chord_m = control.lookahead_min_m;
  const DriveResult floored = driveInSimulator(room, path, control);
  EXPECT_TRUE(near_point.arrived);
  EXPECT_TRUE(floored.arrived);
  EXPECT_GE(near_point.largest_cross_track_m, 0.07) << "the swerve at the held vertices";
  EXPECT_LE(floored.largest_cross_track_m, 0.06);
}

// A 10 m x 10 m room of 0.05 m cells with one wall: the cells east of x = wall_x_m.
OccupancyGrid roomWithWallEastOf(double wall_x_m) {
  OccupancyGrid grid = roomWithDoor(10.0);
  for (int row = 0; row < 200; ++row)
    for (int col = 0; col < 200; ++col)
      if (grid.cellCentre({col, row}).x > wall_x_m) grid.set({col, row}, CellState::kOccupied);
  return grid;
}

// The path the planner gave office_2 seed 3 (issue #19) into a door 0.75 m wide, moved into the
// plain room: it jogs 0.2 m sideways 0.3 m before the door, two turns of 27 and 24 degrees the
// other way 0.45 m apart, and the robot comes to them at cruise speed. Over the turn window the
// two net out to 2 degrees, so neither slows it nor holds the look-ahead point: the robot swings
// through the jog into the jamb. With control.turn_window_peak the jog counts as its first turn
// (held, slowed for), and with control.narrow_room_m the door's 0.125 m beside the robot makes
// both corners turns on the spot; each alone keeps it off the jambs, and both keep it within
// 3 cm of the path. Independent truth: the simulator's collisions and ground truth.
TEST(PathFollowerCorners, ASidewaysJogIntoANarrowDoorIsTakenWithoutTouchingTheJambs) {
  const double door = 0.75;
  const OccupancyGrid grid = roomWithDoor(door);
  const std::vector<Point2> path{{5.2, 1.0}, {5.2, 4.3}, {5.0, 4.7}, {4.9, 6.9}};
  const double room = door / 2 - RobotConfig{}.radius_m;  // beside the robot in the door
  const std::vector<double> rooms{room + 1.0, room, room, room + 1.0};
  ControlConfig control;
  control.slow_for_spot_turns = true;  // as in config/robust.yaml
  control.min_pursuit_chord_m = 0.3;
  const DriveResult netted = driveInSimulator(grid, path, control, {}, rooms);
  control.turn_window_peak = true;
  const DriveResult peaked = driveInSimulator(grid, path, control, {}, rooms);
  control.turn_window_peak = false;
  control.narrow_room_m = 0.2;
  const DriveResult narrow = driveInSimulator(grid, path, control, {}, rooms);
  control.turn_window_peak = true;
  const DriveResult both = driveInSimulator(grid, path, control, {}, rooms);
  EXPECT_GE(netted.collisions, 1) << "the jog taken at cruise speed";
  EXPECT_GE(netted.largest_cross_track_m, 0.1);
  for (const DriveResult& r : {peaked, narrow, both}) {
    EXPECT_TRUE(r.arrived);
    EXPECT_EQ(r.collisions, 0);
    EXPECT_LE(r.largest_cross_track_m, 0.08);
  }
  EXPECT_LE(both.largest_cross_track_m, 0.03);
}

// office_3 seed 1 (issue #19), moved into the plain room: a corner of 22 degrees 0.3 m before a
// door 0.75 m wide. The look-ahead point is held at the vertex, and from there pure pursuit
// rounds the corner outside the path by a share of its look-ahead; with the motors' lag the robot
// swings 0.11 m out, nearly the 0.125 m the door leaves beside it. With control.narrow_room_m
// 0.2 it turns there on the spot (the turn is over narrow_turn_in_place_rad) and stays within
// 3 cm of the path; with room to spare (empty room list) it does as before. Independent truth:
// ground truth against the path's geometry.
TEST(PathFollowerCorners, ACornerJustBeforeANarrowDoorIsTurnedOnTheSpot) {
  const double door = 0.75;
  const OccupancyGrid grid = roomWithDoor(door);
  const std::vector<Point2> path{{6.025, 2.0}, {4.975, 4.65}, {4.975, 5.45}, {4.975, 7.0}};
  const double room = door / 2 - RobotConfig{}.radius_m;
  const std::vector<double> rooms{room + 1.0, room, room, room + 1.0};
  ControlConfig control;
  control.slow_for_spot_turns = true;  // as in config/robust.yaml
  control.min_pursuit_chord_m = 0.3;
  const DriveResult pursued = driveInSimulator(grid, path, control, {}, rooms);
  control.narrow_room_m = 0.2;
  const DriveResult narrow = driveInSimulator(grid, path, control, {}, rooms);
  const DriveResult no_rooms_given = driveInSimulator(grid, path, control);
  EXPECT_TRUE(narrow.arrived);
  EXPECT_GE(pursued.largest_cross_track_m, 0.09) << "the swing out of the corner";
  EXPECT_LE(narrow.largest_cross_track_m, 0.03);
  EXPECT_EQ(narrow.collisions, 0);
  EXPECT_DOUBLE_EQ(no_rooms_given.largest_cross_track_m, pursued.largest_cross_track_m);
}

// office_1 seed 4 (issue #19), moved into the plain room: the robot, off its path, comes to the
// vertex the look-ahead point is held at from 0.5 m away at a slant of 29 degrees to the leg
// before it; the path turns there by 27 degrees the other way, along a wall 0.375 m off. By the
// path's own turn it may come at 0.8 m/s and, having 56 degrees to turn, stops for its turn on
// the spot 9 cm past the vertex (in the mission, with its momentum, into the wall). With
// control.held_turn_from_heading the turn is measured from its slant: more than
// turn_in_place_rad, so it comes at corner speed and stops within 3.5 cm. Independent truth:
// ground truth against the vertex.
TEST(PathFollowerCorners, AHeldVertexComeToAtASlantCountsTheTurnFromTheRobotsHeading) {
  const double wall_offset = RobotConfig{}.radius_m + 0.125;
  const OccupancyGrid grid = roomWithWallEastOf(5.0 + wall_offset);
  const std::vector<Point2> path{{4.9, 3.2}, {4.9, 3.8}, {5.0, 4.0}, {5.0, 6.5}};
  const Point2 vertex = path[2];
  const double arrival = degToRad(34.0);  // the leg before it heads 63 degrees
  const Pose2 start{vertex.x - 0.5 * std::cos(arrival), vertex.y - 0.5 * std::sin(arrival),
                    arrival};
  ControlConfig control;
  control.slow_for_spot_turns = true;  // as in config/robust.yaml
  control.min_pursuit_chord_m = 0.3;
  const DriveResult by_path = driveInSimulator(grid, path, control, start);
  control.held_turn_from_heading = true;
  const DriveResult by_heading = driveInSimulator(grid, path, control, start);
  EXPECT_TRUE(by_path.arrived);
  EXPECT_TRUE(by_heading.arrived);
  EXPECT_GE(by_path.easternmost_m, vertex.x + 0.07) << "the run-on past the vertex";
  EXPECT_LE(by_heading.easternmost_m, vertex.x + 0.035);
  EXPECT_EQ(by_heading.collisions, 0);
}

// ---- bigworld: grid A* through the doors, then the follower in the simulator ----

// A* on 0.2 m cells over cells with clearance >= min_clearance (distance field), with a cost
// that prefers clearance (so paths run through door centres); then greedy line-of-sight
// shortcuts that keep the clearance. Independent of the planning module.
std::vector<Point2> planTestPath(const OccupancyGrid& grid, const DistanceField& field, Point2 from,
                                 Point2 to, double min_clearance) {
  const double cell = 0.2;
  const int cols = static_cast<int>(grid.widthMetres() / cell),
            rows = static_cast<int>(grid.heightMetres() / cell);
  auto centre = [&](int c, int r) {
    return Point2{grid.origin().x + (c + 0.5) * cell, grid.origin().y + (r + 0.5) * cell};
  };
  auto ok = [&](int c, int r) {
    return c >= 0 && r >= 0 && c < cols && r < rows && field.atWorld(centre(c, r)) >= min_clearance;
  };
  auto index = [&](int c, int r) { return r * cols + c; };
  const int sc = static_cast<int>((from.x - grid.origin().x) / cell),
            sr = static_cast<int>((from.y - grid.origin().y) / cell);
  const int gc = static_cast<int>((to.x - grid.origin().x) / cell),
            gr = static_cast<int>((to.y - grid.origin().y) / cell);
  std::vector<double> g(cols * rows, INFINITY);
  std::vector<int> parent(cols * rows, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  g[index(sc, sr)] = 0;
  open.push({0, index(sc, sr)});
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (i == index(gc, gr)) break;
    const int c = i % cols, r = i / cols;
    for (int dc = -1; dc <= 1; ++dc)
      for (int dr = -1; dr <= 1; ++dr) {
        if ((dc == 0 && dr == 0) || !ok(c + dc, r + dr)) continue;
        const double clearance = field.atWorld(centre(c + dc, r + dr));
        const double step =
            std::hypot(dc, dr) * cell * (1.0 + 3.0 * std::max(0.0, 1.2 - clearance));
        const int j = index(c + dc, r + dr);
        if (g[i] + step < g[j]) {
          g[j] = g[i] + step;
          parent[j] = i;
          open.push({g[j] + std::hypot(c + dc - gc, r + dr - gr) * cell, j});
        }
      }
  }
  std::vector<Point2> raw;
  for (int i = index(gc, gr); i != -1; i = parent[i]) raw.push_back(centre(i % cols, i / cols));
  std::reverse(raw.begin(), raw.end());
  auto visible = [&](Point2 a, Point2 b) {
    const int n = static_cast<int>(distance(a, b) / 0.05) + 1;
    for (int k = 0; k <= n; ++k) {
      const double t = double(k) / n;
      if (field.atWorld({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}) < min_clearance)
        return false;
    }
    return true;
  };
  std::vector<Point2> path{raw.front()};
  std::size_t at = 0;
  while (at + 1 < raw.size()) {
    std::size_t next = at + 1;
    for (std::size_t k = raw.size() - 1; k > at + 1; --k)
      if (visible(raw[at], raw[k])) {
        next = k;
        break;
      }
    path.push_back(raw[next]);
    at = next;
  }
  return path;
}

TEST(PathFollowerBigworld, TracksPlannedPathsWithinTenCentimetresRmsWithoutCollision) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/bigworld.yaml");
  const DistanceField field(map.grid);
  struct Leg {
    Point2 from, to;
  };
  // Entrance hall -> library (main corridor, two doors); lab -> gym (three rooms and the south
  // corridor); conference -> open plan.
  const Leg legs[] = {
      {{75.0, 27.5}, {7.0, 19.0}}, {{21.5, 19.0}, {54.0, 22.0}}, {{7.0, 35.0}, {62.0, 38.0}}};
  for (const Leg& leg : legs) {
    const std::vector<Point2> path = planTestPath(map.grid, field, leg.from, leg.to, 0.55);
    ASSERT_GE(path.size(), 2u) << "no test path to " << leg.to.x << "," << leg.to.y
                               << " (clearance " << field.atWorld(leg.from) << ", "
                               << field.atWorld(leg.to) << ")";
    Config config;
    config.marbles.count = 0;
    const double heading = std::atan2(path[1].y - path[0].y, path[1].x - path[0].x);
    Simulator sim(map.grid, config, {path[0].x, path[0].y, heading});
    PathFollower follower(config.control, config.robot);
    follower.setPath(path);
    double sum_sq = 0, max_error = 0;
    int samples = 0, ticks = 0;
    VelocityCommand cmd;
    for (; ticks < 60000 && follower.status() == FollowerStatus::kFollowing; ++ticks) {
      sim.step(cmd);
      const Pose2 truth = sim.truePose();
      cmd = follower.command(truth);  // the estimate: ground truth, to judge the follower alone
      const double e = follower.crossTrackError({truth.x, truth.y});
      sum_sq += e * e;
      max_error = std::max(max_error, e);
      ++samples;
    }
    const double rms = std::sqrt(sum_sq / samples);
    EXPECT_EQ(follower.status(), FollowerStatus::kArrived) << leg.to.x << "," << leg.to.y;
    EXPECT_EQ(sim.collisionCount(), 0);
    EXPECT_LE(rms, 0.10);
    RecordProperty("rms_m_" + std::to_string(static_cast<int>(leg.to.x)), std::to_string(rms));
    std::printf("leg to (%.1f, %.1f): %zu vertices, %.1f s, cross-track RMS %.4f m, max %.3f m\n",
                leg.to.x, leg.to.y, path.size(), sim.time(), rms, max_error);
  }
}

}  // namespace
}  // namespace marblebot
