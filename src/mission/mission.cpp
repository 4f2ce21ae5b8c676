#include "marblebot/mission/mission.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/control/path_follower.h"
#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/vision/marble_map.h"
#include "mission_route.h"

namespace marblebot {

const char* missionPhaseName(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kDriveToNode:
      return "drive_to_node";
    case MissionPhase::kLookAround:
      return "look_around";
    case MissionPhase::kFetchMarble:
      return "fetch_marble";
    case MissionPhase::kBackOff:
      return "back_off";
    case MissionPhase::kRelocalize:
      return "relocalize";
    case MissionPhase::kDone:
      return "done";
  }
  return "done";
}

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string pointText(Point2 p) {
  std::ostringstream out;
  out.precision(4);
  out << "(" << p.x << ", " << p.y << ")";
  return out.str();
}

// A mapped marble's state in the mission.
enum class MarbleTask { kPending, kDone, kGivenUp };

enum class GoalKind { kNone, kNode, kMarble };

}  // namespace

struct Mission::Impl {
  Impl(const OccupancyGrid& map_grid, const Config& cfg, const MissionOptions& opts,
       const Pose2& start)
      : grid(map_grid),
        config(cfg),
        options(opts),
        field(map_grid),
        follower(cfg.control, cfg.robot) {
    if (!start.isFinite()) throw InputError("mission: the start estimate must be finite");
    const RoomsOptions rooms_options = roomsOptionsFromConfig(config);
    rooms = decomposeRooms(grid, field, rooms_options, Point2{start.x, start.y});
    for (const RoomCell& cell : rooms.cells) outlines.push_back(cell.polygon);
    for (const RoomNode& n : rooms.nodes) nodes.push_back({n.id, n.position, false, false});
    const mission_detail::MissionRoute planned = mission_detail::planMissionRoute(
        grid, field, rooms, {start.x, start.y}, options.route, config);
    route = planned.order;
    route_description = planned.description;
    if (!rooms.message.empty()) addEvent(0.0, "rooms: " + rooms.message);
    for (int id : planned.unreachable) {
      nodes[id].skipped = true;
      ++counters.skipped_nodes;
      addEvent(0.0, "node " + std::to_string(id) + " at " + pointText(nodes[id].position) +
                        " cannot be reached from the start: skipped");
    }
    makePlanners();
    if (!options.ompl) buildNodeVisibility();
    if (options.avoidance)
      avoidance = std::make_unique<FuzzyAvoidance>(config.avoidance, config.robot);
  }

  void makePlanners() {
    const PlannerKind kind = options.ompl ? PlannerKind::kOmpl : PlannerKind::kStraight;
    PlannerOptions narrow_options = plannerOptionsFromConfig(config, kind);
    // Wider clearances first: the estimate's error and unmapped clutter eat into the margin.
    for (double margin :
         {config.mission.wide_clearance_margin_m, 0.4 * config.mission.wide_clearance_margin_m}) {
      PlannerOptions options = narrow_options;
      options.clearance_m = config.robot.radius_m + margin;
      if (options.clearance_m > narrow_options.clearance_m + 1e-9)
        wider.push_back(std::make_unique<PathPlanner>(grid, field, options));
    }
    narrow = std::make_unique<PathPlanner>(grid, field, narrow_options);
    if (options.ompl) {
      PlannerOptions straight_options = plannerOptionsFromConfig(config, PlannerKind::kStraight);
      straight = std::make_unique<PathPlanner>(grid, field, straight_options);
    }
  }

  void addEvent(double t, std::string text) { events.push_back({t, std::move(text)}); }

  // --planner straight: which room nodes see each other with a straight segment that keeps
  // the clearance (the seed's section 2.2 moves only along such segments).
  bool straightClear(Point2 a, Point2 b) const {
    return segmentKeepsClearance(field, a, b, 0.5 * grid.resolution(),
                                 narrow->options().clearance_m);
  }
  // Vertices: the room nodes and the room cells' centroids where the robot fits.
  void buildNodeVisibility() {
    for (const RoomNode& node : rooms.nodes) chain_points.push_back(node.position);
    for (const RoomCell& cell : rooms.cells)
      if (field.atWorld(cell.centroid) >= narrow->options().clearance_m)
        chain_points.push_back(cell.centroid);
    const std::size_t n = chain_points.size();
    node_sees.assign(n * n, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        node_sees[i * n + j] = node_sees[j * n + i] =
            straightClear(chain_points[i], chain_points[j]);
  }

  // Shortest chain of clear straight segments from `from` to `to` through room nodes and cell
  // centroids (Dijkstra on the visibility graph); none when no chain exists.
  std::optional<std::vector<Point2>> straightChain(Point2 from, Point2 to) const {
    const std::size_t n = chain_points.size(), source = n, target = n + 1;
    auto position = [&](std::size_t i) {
      return i < n ? chain_points[i] : i == source ? from : to;
    };
    std::vector<char> sees_from(n), sees_to(n);
    for (std::size_t i = 0; i < n; ++i) {
      sees_from[i] = straightClear(from, chain_points[i]);
      sees_to[i] = straightClear(chain_points[i], to);
    }
    auto linked = [&](std::size_t a, std::size_t b) -> bool {
      if (a == source) return b == target ? false : sees_from[b];
      if (b == target) return sees_to[a];
      return node_sees[a * n + b];
    };
    std::vector<double> cost(n + 2, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> previous(n + 2, n + 2);
    std::vector<bool> done(n + 2, false);
    cost[source] = 0.0;
    for (;;) {
      std::size_t u = n + 2;
      for (std::size_t i = 0; i < n + 2; ++i)
        if (!done[i] && std::isfinite(cost[i]) && (u == n + 2 || cost[i] < cost[u])) u = i;
      if (u == n + 2 || u == target) break;
      done[u] = true;
      for (std::size_t v = 0; v < n + 2; ++v) {
        if (v == source || done[v] || v == u || !linked(u, v)) continue;
        const double c = cost[u] + distance(position(u), position(v));
        if (c < cost[v]) cost[v] = c, previous[v] = u;
      }
    }
    if (!std::isfinite(cost[target])) return std::nullopt;
    std::vector<Point2> chain;
    for (std::size_t v = target; v != n + 2; v = previous[v]) chain.push_back(position(v));
    std::reverse(chain.begin(), chain.end());
    return chain;
  }

  // ---- planning ----

  // Where to look around for a node: the node itself when it keeps a comfortable clearance,
  // else the nearest place within 0.75 m that does (nodes may sit at the bare minimum, and the
  // distance field counts to cell centres, half a cell short of the obstacle's edge).
  Point2 lookoutPoint(Point2 node) const {
    const double comfortable = config.robot.radius_m + 0.4 * config.mission.wide_clearance_margin_m;
    return nearestValid(node, comfortable).value_or(node);
  }

  // The nearest place within 0.75 m where the robot fits with the planner's clearance.
  std::optional<Point2> nearestValid(Point2 p, double clearance) const {
    if (field.atWorld(p) >= clearance) return p;
    const double step = grid.resolution();
    const int reach = static_cast<int>(std::ceil(0.75 / step));
    std::optional<Point2> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const Point2 q{p.x + dx * step, p.y + dy * step};
        const double d = std::hypot(dx * step, dy * step);
        if (d < best_d && field.atWorld(q) >= clearance) best_d = d, best = q;
      }
    return best;
  }

  // Wider clearances first (keep away from walls where there is room), then the planner's
  // own; a start or goal just inside the clearance moves to the nearest valid place; an OMPL
  // failure falls back to the straight segment when that keeps the clearance.
  std::optional<std::vector<Point2>> planPath(double t, Point2 from, Point2 to) {
    const auto t0 = Clock::now();
    ++counters.plans;
    std::optional<std::vector<Point2>> path;
    for (const auto& planner : wider) {
      const PlanResult r = planner->plan(from, to);
      if (r.ok()) {
        path = r.waypoints;
        break;
      }
    }
    if (!path) {
      const double clearance = narrow->options().clearance_m;
      const std::optional<Point2> a = nearestValid(from, clearance);
      const std::optional<Point2> b = nearestValid(to, clearance);
      if (a && b) {
        PlanResult r = narrow->plan(*a, *b);
        if (!r.ok() && r.status == PlanStatus::kNoPath && straight) {
          const PlanResult s = straight->plan(*a, *b);
          if (s.ok()) {
            ++counters.straight_fallbacks;
            addEvent(t, "planner found no path to " + pointText(to) +
                            "; the straight segment keeps the clearance: using it");
            r = s;
          }
        }
        // --planner straight: a blocked straight segment becomes a chain of clear straight
        // segments through room nodes and cell centroids; with no such chain the goal cannot
        // be reached this way (driving into the wall would not help).
        if (r.status == PlanStatus::kStraightBlocked) {
          if (const auto chain = straightChain(*a, *b)) {
            r.status = PlanStatus::kOk;
            r.waypoints = *chain;
          }
        }
        if (r.ok()) {
          std::vector<Point2> waypoints = r.waypoints;
          if (distance(waypoints.front(), from) > 1e-9) waypoints.insert(waypoints.begin(), from);
          path = std::move(waypoints);
        }
      }
    }
    if (!path) ++counters.plan_failures;
    planning_s += secondsSince(t0);
    return path;
  }

  // ---- goals ----

  void startGoal(double t, const PoseBelief& belief, GoalKind kind, int id, Point2 point) {
    if (kind != goal_kind || id != goal_id) goal_attempts = 0;
    goal_kind = kind;
    goal_id = id;
    goal_point = point;
    if (++goal_attempts > config.mission.max_attempts) {
      giveUpGoal(t, "after " + std::to_string(config.mission.max_attempts) + " attempts");
      advance(t, belief);
      return;
    }
    const std::optional<std::vector<Point2>> path =
        planPath(t, {belief.pose.x, belief.pose.y}, point);
    if (!path) {
      giveUpGoal(t, "no path");
      advance(t, belief);
      return;
    }
    follower.setPath(*path);
    paths_driven.push_back(*path);
    setPhase(t, kind == GoalKind::kNode ? MissionPhase::kDriveToNode : MissionPhase::kFetchMarble);
  }

  void giveUpGoal(double t, const std::string& why) {
    if (goal_kind == GoalKind::kNode) {
      nodes[goal_id].skipped = true;
      ++counters.skipped_nodes;
      ++route_index;
      addEvent(t, "node " + std::to_string(goal_id) + " at " + pointText(goal_point) +
                      " unreachable (" + why + "): skipped");
    } else if (goal_kind == GoalKind::kMarble) {
      marble_tasks[goal_id] = MarbleTask::kGivenUp;
      ++counters.skipped_marbles;
      addEvent(t, "marble at " + pointText(goal_point) + " unreachable (" + why + "): left");
    }
    goal_kind = GoalKind::kNone;
    goal_id = -1;
  }

  // The next thing to do: a marble worth fetching near here, else the next node, else the
  // marbles left anywhere, else done.
  void advance(double t, const PoseBelief& belief) {
    const bool route_done = route_index >= route.size();
    if (options.collect) {
      const int marble = nearestFetchable(belief.pose, route_done);
      if (marble >= 0) {
        startGoal(t, belief, GoalKind::kMarble, marble, marble_map->marbles()[marble].position);
        return;
      }
    }
    if (!route_done) {
      const int id = route[route_index];
      startGoal(t, belief, GoalKind::kNode, id, lookoutPoint(nodes[id].position));
      return;
    }
    if (phase != MissionPhase::kDone) {
      setPhase(t, MissionPhase::kDone);
      addEvent(t, "route done and no mapped marble left to fetch: mission complete");
    }
  }

  int nearestFetchable(const Pose2& at, bool anywhere) const {
    if (!marble_map) return -1;
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < mapped.size(); ++i) {
      if (marble_tasks[i] != MarbleTask::kPending) continue;
      if (mapped[i].observations < config.mission.fetch_min_observations) continue;
      const double d = std::hypot(mapped[i].position.x - at.x, mapped[i].position.y - at.y);
      if (!anywhere && d > config.mission.fetch_radius_m) continue;
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    return best;
  }

  void setPhase(double t, MissionPhase next) {
    if (next == MissionPhase::kLookAround || next != phase)
      next_frame_t = std::min(next_frame_t, t);
    phase = next;
    progress.clear();
  }

  // ---- per decision ----

  VelocityCommand decide(double t, const PoseBelief& belief, const LaserScan& scan) {
    ++counters.decisions;
    if (!started) {
      started = true;
      advance(t, belief);
    }
    if (phase == MissionPhase::kDone) return {};
    if (isLost(belief) && phase != MissionPhase::kRelocalize) {
      std::ostringstream text;
      text.precision(3);
      text << "localization " << (belief.lost ? "lost" : "uncertain") << " (spread "
           << belief.position_sd_m << " m): stopping to relocalize";
      addEvent(t, text.str());
      ++counters.relocalizations;
      resume_phase = phase;
      relocalize_since = t;
      phase = MissionPhase::kRelocalize;
    }
    switch (phase) {
      case MissionPhase::kRelocalize:
        return relocalize(t, belief);
      case MissionPhase::kBackOff: {
        // A round robot turning on the spot touches nothing new; reversing blind (the lidar
        // does not see behind) could.
        const double error = angleDifference(backoff_heading, belief.pose.theta);
        if (t < backoff_until && std::abs(error) > 0.15)
          return {0.0,
                  std::clamp(config.control.heading_gain * error, -config.robot.max_turn_rate_rad_s,
                             config.robot.max_turn_rate_rad_s)};
        resumeGoal(t, belief);
        return {};
      }
      case MissionPhase::kLookAround:
        return lookAround(t, belief);
      case MissionPhase::kDriveToNode:
      case MissionPhase::kFetchMarble:
        return drive(t, belief, scan);
      case MissionPhase::kDone:
        break;
    }
    return {};
  }

  bool isLost(const PoseBelief& belief) const {
    return belief.lost || !(belief.position_sd_m <= config.mission.lost_position_sd_m);
  }

  VelocityCommand relocalize(double t, const PoseBelief& belief) {
    const bool settled =
        !belief.lost && belief.position_sd_m <= 0.7 * config.mission.lost_position_sd_m;
    const bool timed_out = t - relocalize_since > config.mission.relocalize_timeout_s;
    if (!settled && !timed_out) return {0.0, config.mission.relocalize_turn_rate_rad_s};
    std::ostringstream text;
    text.precision(3);
    if (settled)
      text << "relocalized after " << t - relocalize_since << " s";
    else
      text << "relocalization timed out after " << t - relocalize_since << " s: carrying on";
    addEvent(t, text.str());
    phase = resume_phase;
    if (phase == MissionPhase::kLookAround) {
      last_heading = belief.pose.theta;
      return {};
    }
    resumeGoal(t, belief);
    return {};
  }

  void resumeGoal(double t, const PoseBelief& belief) {
    if (goal_kind == GoalKind::kNone) {
      advance(t, belief);
      return;
    }
    startGoal(t, belief, goal_kind, goal_id, goal_point);
  }

  VelocityCommand lookAround(double t, const PoseBelief& belief) {
    look_turned += std::abs(angleDifference(belief.pose.theta, last_heading));
    last_heading = belief.pose.theta;
    if (look_turned < degToRad(config.mission.look_turn_deg))
      return {0.0, config.mission.look_turn_rate_rad_s};
    advance(t, belief);
    return {};
  }

  void arrived(double t, const PoseBelief& belief) {
    if (goal_kind == GoalKind::kNode) {
      nodes[goal_id].visited = true;
      ++route_index;
      goal_kind = GoalKind::kNone;
      if (config.mission.look_turn_deg > 0) {
        look_turned = 0.0;
        last_heading = belief.pose.theta;
        setPhase(t, MissionPhase::kLookAround);
        return;
      }
    } else if (goal_kind == GoalKind::kMarble) {
      markDone(goal_id);
      ++counters.fetched_marbles;
      goal_kind = GoalKind::kNone;
    }
    advance(t, belief);
  }

  bool stuck(double t, const Pose2& pose) {
    progress.push_back({t, {pose.x, pose.y}});
    while (progress.size() > 2 && t - progress[1].first >= config.mission.stuck_window_s)
      progress.pop_front();
    if (t - progress.front().first < config.mission.stuck_window_s) return false;
    return distance(progress.front().second, Point2{pose.x, pose.y}) <
           config.mission.stuck_distance_m;
  }

  VelocityCommand drive(double t, const PoseBelief& belief, const LaserScan& scan) {
    if (goal_kind == GoalKind::kNone) {  // the marble was reported collected on the way
      advance(t, belief);
      return {};
    }
    const Point2 here{belief.pose.x, belief.pose.y};
    const bool at_marble =
        goal_kind == GoalKind::kMarble && distance(here, goal_point) < config.mission.fetch_reach_m;
    VelocityCommand command = follower.command(belief.pose);
    if (at_marble || follower.status() == FollowerStatus::kArrived) {
      arrived(t, belief);
      return {};
    }
    if (stuck(t, belief.pose)) {
      ++counters.stuck_backoffs;
      addEvent(t, "stuck near " + pointText(here) + ": turning to open space and replanning");
      backoff_until = t + config.mission.backoff_s;
      backoff_heading = belief.pose.theta + mostOpenBearing(scan);
      phase = MissionPhase::kBackOff;
      progress.clear();
      return {};
    }
    if (avoidance) command = shapeWithAvoidance(command, belief, scan);
    return command;
  }

  // Bearing (robot frame) of the longest lidar return, averaged over a few neighbours.
  static double mostOpenBearing(const LaserScan& scan) {
    const std::size_t n = scan.ranges.size();
    double best = -1.0, bearing = 0.0;
    for (std::size_t i = 2; i + 2 < n; ++i) {
      double sum = 0.0;
      for (std::size_t k = i - 2; k <= i + 2; ++k)
        sum += std::isfinite(scan.ranges[k]) ? scan.ranges[k] : scan.range_max_m;
      if (sum > best) best = sum, bearing = scan.beamAngle(i) + scan.mount.theta;
    }
    return bearing;
  }

  // Fuzzy avoidance takes over when something is close ahead that the map does not explain:
  // the planned path already keeps the clearance from mapped walls, so walls and clutter the
  // path passes do not make the robot swerve (measured: swerving near mapped clutter caused
  // more contacts than it avoided). Returns from mapped marbles
  // are masked: they are targets, and touching one collects it.
  VelocityCommand shapeWithAvoidance(const VelocityCommand& follow, const PoseBelief& belief,
                                     const LaserScan& scan) {
    masked = scan;
    maskMappedMarbles(masked, belief.pose);
    const double half_centre = 0.5 * config.avoidance.centre_fraction *
                               (scan.angle_increment_rad * (scan.ranges.size() - 1));
    // Something beyond the end of the path is not in the way.
    const double goal_range = follower.remainingDistance() + config.robot.radius_m;
    bool engage = false;
    const Pose2 scanner = belief.pose.compose(scan.mount);
    for (std::size_t i = 0; i < masked.ranges.size() && !engage; ++i) {
      const double angle = std::abs(normalizeAngle(scan.beamAngle(i) + scan.mount.theta));
      const double r = masked.ranges[i];
      if (angle > half_centre || !(r < config.mission.avoidance_engage_m) || r > goal_range)
        continue;
      const std::optional<double> expected = castRayOnGrid(
          grid, {scanner.x, scanner.y}, scanner.theta + scan.beamAngle(i), scan.range_max_m);
      engage = !expected || r < *expected - 0.3;
    }
    if (!engage) return follow;
    ++counters.avoidance_ticks;
    return avoidance->decide(masked, follower.lookaheadBearing());
  }

  void maskMappedMarbles(LaserScan& scan, const Pose2& pose) const {
    if (!marble_map) return;
    const Pose2 scanner = pose.compose(scan.mount);
    const double radius = config.vision.marble_radius_m + config.mission.marble_mask_margin_m;
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (!std::isfinite(r)) continue;
      const double a = scanner.theta + scan.beamAngle(i);
      const Point2 hit{scanner.x + r * std::cos(a), scanner.y + r * std::sin(a)};
      for (std::size_t m = 0; m < mapped.size(); ++m)
        if (marble_tasks[m] == MarbleTask::kPending && distance(hit, mapped[m].position) < radius) {
          scan.ranges[i] = std::numeric_limits<double>::infinity();
          break;
        }
    }
  }

  // ---- sensors ----

  void markDone(int marble) {
    marble_tasks[marble] = MarbleTask::kDone;
    done_observations[marble] = marble_map->marbles()[marble].observations;
  }

  // A marble counted collected (by the collector near it, or by reaching it) that the camera
  // keeps seeing is still there: fetch it again.
  void reopenMarblesSeenAgain(double t) {
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    for (std::size_t i = 0; i < mapped.size(); ++i)
      if (marble_tasks[i] == MarbleTask::kDone &&
          mapped[i].observations >=
              done_observations[i] + config.mission.fetch_min_observations + 1) {
        marble_tasks[i] = MarbleTask::kPending;
        addEvent(t, "marble at " + pointText(mapped[i].position) +
                        " seen again after it was counted collected: fetching it");
      }
  }

  void collectorTriggered(const PoseBelief& belief) {
    ++counters.collector_triggers;
    if (!marble_map) return;
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    // Touching means centres robot_r + marble_r apart; marbles' centres are far further apart
    // than the 0.3 m allowed here for the estimate's error.
    const double reach = config.robot.radius_m + config.vision.marble_radius_m + 0.3;
    int best = -1;
    double best_d = reach;
    for (std::size_t i = 0; i < mapped.size(); ++i) {
      const double d =
          std::hypot(mapped[i].position.x - belief.pose.x, mapped[i].position.y - belief.pose.y);
      if (marble_tasks[i] == MarbleTask::kPending && d < best_d)
        best_d = d, best = static_cast<int>(i);
    }
    if (best < 0) return;
    markDone(best);
    if (goal_kind == GoalKind::kMarble && goal_id == best) {
      ++counters.fetched_marbles;
      goal_kind = GoalKind::kNone;  // drive() moves on at the next decision
    }
  }

  double frameRate() const {
    double rate = 0.0;
    switch (phase) {
      case MissionPhase::kLookAround:
        rate = config.mission.frame_rate_turning_hz;
        break;
      case MissionPhase::kFetchMarble:
        rate = config.mission.frame_rate_approach_hz;
        break;
      case MissionPhase::kDriveToNode:
        rate = config.mission.frame_rate_driving_hz;
        break;
      default:
        rate = 0.0;  // backing off, relocalizing (the pose is doubtful), done
    }
    return std::min(rate, config.camera.rate_hz);
  }

  bool wantsFrame(double t) const {
    if (!options.vision) return false;
    const double rate = frameRate();
    return rate > 0.0 && t + 1e-9 >= next_frame_t;
  }

  void frameTaken(double t, const std::vector<MarbleDetection>& kept) {
    const double rate = frameRate();
    next_frame_t = t + (rate > 0 ? 1.0 / rate : 1.0);
    ++counters.frames;
    if (!marble_map) return;
    marble_tasks.resize(marble_map->marbles().size(), MarbleTask::kPending);
    done_observations.resize(marble_map->marbles().size(), 0);
    if (!kept.empty()) reopenMarblesSeenAgain(t);
  }

  const OccupancyGrid& grid;
  Config config;
  MissionOptions options;
  DistanceField field;
  RoomDecomposition rooms;
  std::vector<int> route;
  std::string route_description;
  std::size_t route_index = 0;
  std::vector<NodeRecord> nodes;
  std::vector<std::vector<Point2>> outlines;
  std::vector<std::vector<Point2>> paths_driven;

  std::vector<std::unique_ptr<PathPlanner>> wider;  // larger clearances, tried first
  std::unique_ptr<PathPlanner> narrow, straight;
  PathFollower follower;
  std::unique_ptr<FuzzyAvoidance> avoidance;
  LaserScan masked;
  const MarbleMap* marble_map = nullptr;  // the robot's marble map (from each Perception)
  std::vector<MarbleTask> marble_tasks;
  std::vector<int> done_observations;  // per mapped marble: its observations when counted done

  bool started = false;
  MissionPhase phase = MissionPhase::kDriveToNode;
  MissionPhase resume_phase = MissionPhase::kDriveToNode;
  GoalKind goal_kind = GoalKind::kNone;
  int goal_id = -1;
  Point2 goal_point{};
  int goal_attempts = 0;
  double look_turned = 0.0, last_heading = 0.0;
  double backoff_until = 0.0;
  double backoff_heading = 0.0;
  std::vector<Point2> chain_points;  // --planner straight: vertices of the visibility graph
  std::vector<char> node_sees;       // their mutual visibility, n x n
  double relocalize_since = 0.0;
  std::deque<std::pair<double, Point2>> progress;  // (t, estimate) per decision while driving
  double next_frame_t = 0.0;

  std::vector<MissionEvent> events;
  MissionCounters counters;
  double planning_s = 0.0;
};

Mission::Mission(const OccupancyGrid& grid, const Config& config, const MissionOptions& options,
                 const Pose2& start_estimate)
    : impl_(std::make_unique<Impl>(grid, config, options, start_estimate)) {}
Mission::~Mission() = default;

std::optional<VelocityCommand> Mission::decide(const Perception& now) {
  impl_->marble_map = now.marbles;
  if (!now.scan) return std::nullopt;
  return impl_->decide(now.t_s, now.belief, *now.scan);
}
void Mission::collectorTriggered(const Perception& now) {
  impl_->marble_map = now.marbles;
  impl_->collectorTriggered(now.belief);
}
bool Mission::wantsFrame(double t_s) const {
  return impl_->wantsFrame(t_s);
}
bool Mission::trustsPose(const PoseBelief& belief) const {
  return !impl_->isLost(belief);
}
void Mission::frameTaken(const Perception& now, const std::vector<MarbleDetection>& kept) {
  impl_->marble_map = now.marbles;
  impl_->frameTaken(now.t_s, kept);
}
bool Mission::finished() const {
  return impl_->phase == MissionPhase::kDone;
}
MissionPhase Mission::phase() const {
  return impl_->phase;
}
const std::vector<MissionEvent>& Mission::events() const {
  return impl_->events;
}
const MissionCounters& Mission::counters() const {
  return impl_->counters;
}
const std::vector<NodeRecord>& Mission::nodes() const {
  return impl_->nodes;
}
const std::vector<int>& Mission::routeOrder() const {
  return impl_->route;
}
std::string Mission::routeDescription() const {
  return impl_->route_description;
}
const std::vector<std::vector<Point2>>& Mission::roomOutlines() const {
  return impl_->outlines;
}
const std::vector<std::vector<Point2>>& Mission::pathsDriven() const {
  return impl_->paths_driven;
}
const std::vector<Point2>* Mission::currentPath() const {
  const MissionPhase p = impl_->phase;
  const bool following = p == MissionPhase::kDriveToNode || p == MissionPhase::kFetchMarble;
  return following ? &impl_->follower.path() : nullptr;
}
double Mission::planningSeconds() const {
  return impl_->planning_s;
}

}  // namespace marblebot
