// The mission's phase machine. Its parts: the visiting order (mission_route.h), the legs'
// planning (leg_planner.h), the marbles' account (marble_ledger.h), the camera's schedule
// (camera_schedule.h), and from the avoidance module the gate that says when fuzzy avoidance
// takes over (avoidance_gate.h).
#include "marblebot/mission/mission.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "blocked_passages.h"
#include "camera_schedule.h"
#include "doorway_watch.h"
#include "leg_planner.h"
#include "marble_ledger.h"
#include "marble_place.h"
#include "marblebot/avoidance/avoidance_gate.h"
#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/avoidance/lidar_sectors.h"
#include "marblebot/control/path_follower.h"
#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/raster.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/rooms/decomposition.h"
#include "marblebot/rooms/route.h"
#include "marblebot/vision/marble_map.h"
#include "mission_route.h"
#include "view_coverage.h"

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
    case MissionPhase::kWaitForPassage:
      return "wait_for_passage";
    case MissionPhase::kDone:
      return "done";
  }
  return "done";
}

MissionSetup missionSetupFromConfig(const Config& config) {
  MissionSetup s;
  s.robot = config.robot;
  s.control = config.control;
  s.avoidance = config.avoidance;
  s.mission = config.mission;
  s.rooms = config.rooms;
  s.planning = config.planning;
  s.camera = config.camera;
  s.vision = config.vision;
  s.seed = config.sim.seed;
  s.known_marbles = config.mission.marbles_known ? config.marbles.count : 0;
  return s;
}

namespace {

using mission_detail::BlockedPassage;
using mission_detail::BlockedPassages;
using mission_detail::CameraSchedule;
using mission_detail::DoorwayWatch;
using mission_detail::Leg;
using mission_detail::LegPlanner;
using mission_detail::MarbleLedger;
using mission_detail::ViewCoverage;
using mission_detail::ViewFrom;

std::string pointText(Point2 p) {
  std::ostringstream out;
  out.precision(4);
  out << "(" << p.x << ", " << p.y << ")";
  return out.str();
}

enum class GoalKind { kNone, kNode, kMarble };

// The path ahead is sampled this often for the blocked-passage corridor (m): well under the
// corridor's half width, so the sampled corridor has no gaps worth a return.
constexpr double kPassageSampleStepM = 0.1;

// Waiting for a blockage to clear, the robot turns until the nearest one it cannot see is this
// far inside the lidar's field of view (rad): the beams through it judge it seen through.
constexpr double kWaitViewMarginRad = 0.35;

// A goal with no path while blockages are marked is left for the route's end up to this many
// times (each time the route is done the marks are forgotten and the goals left tried again):
// people who stood in the way the first time have walked on by the second or third.
constexpr int kLaterRounds = 3;

// mission.reject_unround_marbles: a mapped marble is checked with the scanner within this of it
// (m; the beams 1.35 degrees apart still put a dozen returns on it), returns within its radius
// plus kRoundCheckNearM of it count (m), at least this many, and this share of them must lie
// within kRoundCheckSurfaceM of its surface (m: the lidar's noise and the map's position error
// are centimetres).
constexpr double kRoundCheckRangeM = 3.0;
constexpr double kRoundCheckNearM = 0.3;
constexpr int kRoundCheckMinReturns = 5;
constexpr double kRoundCheckSurfaceM = 0.1;
constexpr double kRoundCheckMinShare = 0.5;
// The returns' own circle (of the marble's radius) is taken for the marble's place when its
// centre is at most this far from the mapped one (m): a few sightings at range put a marble up
// to 0.4 m off (office_8 seed 4 of issue #19's runs), and the see-through check must judge the
// marble where it is.
constexpr double kReturnsCentreMaxOffsetM = 0.5;
// What the lidar says of a mapped marble on one scan (mission.reject_unround_marbles): whether
// its returns are round, and how closely the circle of its radius fitted them (RMS, m; infinite
// when there was no fit).
struct RoundVerdict {
  bool round = false;
  double fit_rms_m = std::numeric_limits<double>::infinity();
};
// With mission.round_fit_max_rms_m, a close fit of a radius off the marble's says it is not a
// marble only from returns spanning at least this (m): on a shorter arc the lidar's noise puts
// the fit of a true marble at 0.3 m now and then, closely (office_5 seed 1: 0.3-0.35 m, RMS
// 0.01 m, from 0.8 m), where a red box's corner fits 0.12 m loosely (RMS 0.05 m).
constexpr double kRadiusVerdictMinChordM = 0.45;
// Returns spanning less than this (m) are too short an arc to tell a circle's radius by.
constexpr double kRoundCheckMinChordM = 0.3;
// A marble is solid: this many beams that pass through the disc its radius less
// kSeeThroughMarginM (m: the marble map's position error) round the centre, and return more than
// kSeeThroughSlackM (m: noise, mixed pixels) beyond where they enter it, say there is none there,
// whatever its sliver of returns looks like (a small red box taken for a marble: its face is too
// short an arc to judge, and the beams beside it pass where the marble would be).
constexpr int kSeeThroughMinBeams = 2;
constexpr double kSeeThroughMarginM = 0.3;
constexpr double kSeeThroughSlackM = 0.1;

// mission.mark_when_stuck: returns within this of the robot's hull held it (m): avoidance's
// reach (avoidance_engage_m 0.45) and the corridor beside it, with room to spare.
constexpr double kStuckMarkReachM = 1.0;

// mission.avoidance_contact_margin_m: returns this far ahead of the robot's hull (m) may be
// about to touch it (at cruise speed, 0.15 s of driving).
constexpr double kContactAheadM = 0.15;

AvoidanceGateOptions gateOptions(const MissionSetup& s) {
  AvoidanceGateOptions o;
  o.centre_fraction = s.avoidance.centre_fraction;
  o.engage_range_m = s.mission.avoidance_engage_m;
  o.unexplained_margin_m = s.mission.avoidance_unexplained_m;
  o.mask_radius_m = s.vision.marble_radius_m + s.mission.marble_mask_margin_m;
  o.min_beams = s.mission.avoidance_min_beams;
  if (s.mission.avoidance_contact_margin_m > 0.0) {
    o.contact_half_width_m = s.robot.radius_m + s.mission.avoidance_contact_margin_m;
    o.contact_length_m = s.robot.radius_m + kContactAheadM;
  }
  if (s.mission.avoidance_corridor_margin_m > 0.0) {
    o.corridor_half_width_m = s.robot.radius_m + s.mission.avoidance_corridor_margin_m;
    o.corridor_length_m = s.robot.radius_m + s.mission.avoidance_engage_m;
  }
  return o;
}

mission_detail::BlockedPassageOptions blockedPassageOptions(const MissionSetup& s) {
  mission_detail::BlockedPassageOptions o;
  o.corridor_half_width_m = s.robot.radius_m + s.mission.blocked_corridor_margin_m;
  o.look_ahead_m = s.mission.blocked_look_ahead_m;
  o.min_map_distance_m = s.mission.blocked_min_map_distance_m;
  o.min_width_m = s.mission.blocked_min_width_m;
  o.marble_radius_m = s.vision.marble_radius_m;
  o.marble_rms_m = s.mission.blocked_marble_rms_m;
  o.marble_radius_tolerance_m = s.mission.blocked_marble_radius_tolerance_m;
  o.min_returns = s.mission.blocked_min_returns;
  o.persist_s = s.mission.blocked_persist_s;
  o.mask_radius_m = s.vision.marble_radius_m + s.mission.marble_mask_margin_m;
  return o;
}

// Doorways are judged as the blocked passages judge a marble's returns.
mission_detail::DoorwayWatchOptions doorwayWatchOptions(const MissionSetup& s) {
  mission_detail::DoorwayWatchOptions o;
  o.marble_radius_m = s.vision.marble_radius_m;
  o.marble_rms_m = s.mission.blocked_marble_rms_m;
  o.marble_radius_tolerance_m = s.mission.blocked_marble_radius_tolerance_m;
  return o;
}

// The camera's coverage as the rooms module assumed it (its range), with the field's edges
// narrowed by the margin a marble's width needs to be detected whole.
mission_detail::ViewCoverageOptions viewCoverageOptions(const MissionSetup& s) {
  mission_detail::ViewCoverageOptions o;
  o.range_m = s.rooms.coverage_range_m;
  o.frame_range_m = std::max(s.rooms.coverage_range_m, s.mission.view_frame_range_m);
  o.half_fov_rad = std::max(0.0, 0.5 * s.camera.hfov_rad - degToRad(s.mission.view_fov_margin_deg));
  o.marble_radius_m = s.vision.marble_radius_m;
  o.min_unseen_m2 = s.mission.view_min_unseen_m2;
  o.whole_marble = s.mission.view_whole_marble;
  return o;
}

}  // namespace

struct Mission::Impl {
  Impl(const OccupancyGrid& map_grid, const DistanceField& map_field, const MissionSetup& s,
       const MissionOptions& opts, const Pose2& start)
      : grid(map_grid),
        setup(s),
        options(opts),
        field(map_field),
        follower(s.control, s.robot),
        ledger(s.mission.fetch_min_observations),
        gate(map_grid, gateOptions(s)),
        camera(s.mission, s.camera, opts.vision) {
    if (!start.isFinite()) throw InputError("mission: the start estimate must be finite");
    start_point = {start.x, start.y};
    const RoomsOptions rooms_options = roomsOptionsFromConfig(setup.robot, setup.rooms);
    rooms = decomposeRooms(grid, field, rooms_options, Point2{start.x, start.y});
    for (const RoomCell& cell : rooms.cells) outlines.push_back(cell.polygon);
    for (const RoomNode& n : rooms.nodes) nodes.push_back({n.id, n.position, false, false});
    const mission_detail::MissionRoute planned = mission_detail::planMissionRoute(
        grid, field, rooms, {start.x, start.y}, options.route, setup);
    route = planned.order;
    route_description = planned.description;
    route_length_m = planned.length_m;
    route_legs_m = planned.leg_m;
    if (!rooms.message.empty()) addEvent(0.0, "rooms: " + rooms.message);
    for (int id : planned.unreachable) {
      nodes[id].skipped = true;
      ++counters.skipped_nodes;
      addEvent(0.0, "node " + std::to_string(id) + " at " + pointText(nodes[id].position) +
                        " cannot be reached from the start: skipped");
    }
    if (rules().blocked_passages)
      blocked = std::make_unique<BlockedPassages>(grid, field, blockedPassageOptions(setup));
    if (blocked && rules().watch_doorways)
      doorway_watch = std::make_unique<DoorwayWatch>(grid, doorwayWatchOptions(setup));
    makeLegPlanner();
    if (options.avoidance)
      avoidance = std::make_unique<FuzzyAvoidance>(setup.avoidance, setup.robot);
    if (options.vision && (rules().view_turns || rules().skip_seen_nodes))
      coverage = std::make_unique<ViewCoverage>(grid, field, view_options);
    if (options.collect && rules().fetch_on_the_way)
      geodesic = std::make_unique<GeodesicGrid>(
          grid, field, routeOptionsFromConfig(setup.robot, setup.rooms).clearance_m,
          setup.rooms.geodesic_cell_m);
  }

  void addEvent(double t, std::string text) { events.push_back({t, std::move(text)}); }

  // The planning map: the map, with the passages found blocked (mission.blocked_passages).
  const OccupancyGrid& planningGrid() const { return blocked ? blocked->grid() : grid; }
  const DistanceField& planningField() const { return blocked ? blocked->field() : field; }

  // The legs are planned on the planning map.
  void makeLegPlanner() {
    if (legs) planning_s_before += legs->planningSeconds();
    legs = std::make_unique<LegPlanner>(planningGrid(), planningField(), rooms,
                                        mission_detail::legPlannerOptions(setup, options.ompl));
  }
  const MissionConfig& rules() const { return setup.mission; }

  // ---- goals ----

  std::optional<std::vector<Point2>> planPath(double t, Point2 from, Point2 to) {
    ++counters.plans;
    Leg leg = legs->plan(from, to);
    if (leg.straight_fallback) {
      ++counters.straight_fallbacks;
      addEvent(t, "planner found no path to " + pointText(to) +
                      "; the straight segment keeps the clearance: using it");
    }
    if (!leg.path) ++counters.plan_failures;
    return std::move(leg.path);
  }

  void startGoal(double t, const PoseBelief& belief, GoalKind kind, int id, Point2 point) {
    if (kind != goal_kind || id != goal_id) goal_attempts = 0;
    goal_kind = kind;
    goal_id = id;
    goal_point = point;
    if (++goal_attempts > rules().max_attempts) {
      giveUpGoal(t, "after " + std::to_string(rules().max_attempts) + " attempts");
      advance(t, belief);
      return;
    }
    if (blocked) blocked->resetCandidate();
    const std::optional<std::vector<Point2>> path =
        planPath(t, {belief.pose.x, belief.pose.y}, point);
    if (!path) {
      if (waitForPassageToClear(t)) return;
      if (!leaveForLater(t)) giveUpGoal(t, noPathReason());
      advance(t, belief);
      return;
    }
    follower.setPath(
        *path, setup.control.narrow_room_m > 0.0
                   ? mission_detail::roomBesidePath(*path, planningField(), setup.robot.radius_m)
                   : std::vector<double>{});
    paths_driven.push_back(*path);
    setPhase(t, kind == GoalKind::kNode ? MissionPhase::kDriveToNode : MissionPhase::kFetchMarble);
  }

  // mission.blocked_wait_s: the first goal found without a path since a blockage was marked
  // waits for it to clear: a person standing in a doorway walks on, and the blockage seen
  // through is taken back (takeBackSeenThrough). Returns whether the robot now waits.
  bool waitForPassageToClear(double t) {
    if (!blocked || blocked->passages().empty() || rules().blocked_wait_s <= 0.0 ||
        goal_kind == GoalKind::kNone || counters.passages_blocked <= passages_waited_for)
      return false;
    passages_waited_for = counters.passages_blocked;
    --goal_attempts;  // the wait's retry is not another attempt at the goal
    wait_until = t + rules().blocked_wait_s;
    passage_taken_back = false;
    addEvent(t, "no path to " + pointText(goal_point) + " with " +
                    std::to_string(blocked->passages().size()) +
                    " passage(s) marked blocked: waiting up to " +
                    std::to_string(static_cast<int>(rules().blocked_wait_s)) +
                    " s for them to clear");
    setPhase(t, MissionPhase::kWaitForPassage);
    return true;
  }

  VelocityCommand waitForPassage(double t, const PoseBelief& belief, const LaserScan& scan) {
    if (!passage_taken_back && t < wait_until) return turnToUnseenBlockage(belief, scan);
    if (passage_taken_back) addEvent(t, "a blockage cleared: planning again");
    resumeGoal(t, belief);
    return {};
  }

  // While waiting, the robot turns on the spot (at look_turn_rate_rad_s) towards the nearest
  // marked blockage within the lidar's range that its field of view leaves out (a lidar of less
  // than 360 degrees cannot see a blockage behind it taken back); it stands once that is in view
  // with kWaitViewMarginRad to spare.
  VelocityCommand turnToUnseenBlockage(const PoseBelief& belief, const LaserScan& scan) const {
    if (scan.ranges.empty()) return {};
    const Pose2 scanner = belief.pose.compose(scan.mount);
    const double first = scan.angle_min_rad + kWaitViewMarginRad;
    const double last = scan.beamAngle(scan.ranges.size() - 1) - kWaitViewMarginRad;
    std::optional<double> turn;  // bearing of the nearest blockage out of view, scanner frame
    double nearest = scan.range_max_m;
    for (const BlockedPassage& p : blocked->passages()) {
      const Point2 m = p.middle();
      const double d = distance(m, Point2{scanner.x, scanner.y});
      const double bearing =
          normalizeAngle(std::atan2(m.y - scanner.y, m.x - scanner.x) - scanner.theta);
      if (d >= nearest || (bearing >= first && bearing <= last)) continue;
      nearest = d;
      turn = bearing;
    }
    if (!turn) return {};
    return {0.0, std::copysign(rules().look_turn_rate_rad_s, *turn)};
  }

  // A goal the planning map has no path to while blockages are marked (every goal left after the
  // setup was reachable on the map) is left for the route's end, up to kLaterRounds times: a
  // blockage may be someone standing in the way, taken back when seen through. Returns whether
  // it was.
  bool leaveForLater(double t) {
    if (!blocked || blocked->passages().empty() || goal_kind == GoalKind::kNone) return false;
    const std::pair<bool, int> key{goal_kind == GoalKind::kNode, goal_id};
    if (++times_left_for_later[key] > kLaterRounds) return false;
    ++counters.goals_left_for_later;
    const std::string what =
        goal_kind == GoalKind::kNode ? "node " + std::to_string(goal_id) + " at " : "marble at ";
    addEvent(t, what + pointText(goal_point) + ": no path on the planning map with " +
                    std::to_string(blocked->passages().size()) +
                    " passage(s) marked blocked: left for the route's end");
    if (goal_kind == GoalKind::kNode) {
      later_nodes.push_back(goal_id);
      ++route_index;
    } else {
      ledger.giveUp(goal_id);
      later_marbles.push_back(goal_id);
    }
    goal_kind = GoalKind::kNone;
    goal_id = -1;
    return true;
  }

  // The route done, the goals left for later are tried again (nodes appended to the route,
  // marbles pending again); returns whether there were any.
  bool tryLeftForLater(double t) {
    if (later_nodes.empty() && later_marbles.empty()) return false;
    addEvent(t, "trying again the " + std::to_string(later_nodes.size()) + " node(s) and " +
                    std::to_string(later_marbles.size()) +
                    " marble(s) left for the route's end, with the " +
                    std::to_string(blocked->passages().size()) +
                    " blockage(s) marked forgotten (those still there are found again)");
    blocked->forgetAll();
    makeLegPlanner();
    for (int id : later_nodes) {
      route.push_back(id);
      route_legs_m.push_back(0.0);  // not planned with the route: no leg length
    }
    for (int id : later_marbles) ledger.reopen(id);
    later_nodes.clear();
    later_marbles.clear();
    return true;
  }

  std::string noPathReason() const {
    const std::size_t n = blocked ? blocked->passages().size() : 0;
    if (n == 0) return "no path";
    return "no path on the planning map with " + std::to_string(n) + " passage" +
           (n == 1 ? "" : "s") + " marked blocked";
  }

  void giveUpGoal(double t, const std::string& why) {
    if (goal_kind == GoalKind::kNode) {
      nodes[goal_id].skipped = true;
      ++counters.skipped_nodes;
      ++route_index;
      addEvent(t, "node " + std::to_string(goal_id) + " at " + pointText(goal_point) +
                      " unreachable (" + why + "): skipped");
    } else if (goal_kind == GoalKind::kMarble) {
      ledger.giveUp(goal_id);
      ++counters.skipped_marbles;
      addEvent(t, "marble at " + pointText(goal_point) + " unreachable (" + why + "): left");
    }
    goal_kind = GoalKind::kNone;
    goal_id = -1;
  }

  // The next thing to do: a marble worth fetching near here, else the next node, else the
  // marbles left anywhere, else done.
  void advance(double t, const PoseBelief& belief) {
    const Point2 here{belief.pose.x, belief.pose.y};
    passOverSeenNodes(t);
    if (route_index >= route.size()) tryLeftForLater(t);
    const bool route_done = route_index >= route.size();
    if (options.collect && marble_map) {
      int marble = geodesic && !route_done
                       ? marbleToFetchNow(here, std::nullopt)
                       : ledger.nearestFetchable(marble_map->marbles(), here,
                                                 rules().fetch_radius_m, route_done);
      // The route done, a marble seen fewer times is worth the trip too: close by, the camera
      // sees it again (or the trip shows nothing there).
      if (marble < 0 && route_done)
        marble =
            ledger.nearestSeen(marble_map->marbles(), here, rules().fetch_min_observations_at_end);
      if (marble >= 0) {
        startGoal(t, belief, GoalKind::kMarble, marble, marble_map->marbles()[marble].position);
        return;
      }
    }
    if (route_done && rules().repeat_route && !route.empty()) {
      route_index = 0;
      addEvent(t, "route done: starting it again (mission.repeat_route)");
      advance(t, belief);
      return;
    }
    if (!route_done) {
      const int id = route[route_index];
      startGoal(t, belief, GoalKind::kNode, id, lookout(id));
      return;
    }
    if (phase != MissionPhase::kDone) {
      setPhase(t, MissionPhase::kDone);
      addEvent(t, "route done and no mapped marble left to fetch: mission complete");
    }
  }

  Point2 lookout(int node) {
    if (lookouts.empty()) lookouts.resize(nodes.size());
    if (!lookouts[node]) lookouts[node] = legs->lookoutPoint(nodes[node].position);
    return *lookouts[node];
  }

  // mission.skip_seen_nodes: the next route nodes whose view holds nothing unseen are passed.
  void passOverSeenNodes(double t) {
    if (!coverage || !rules().skip_seen_nodes) return;
    while (route_index < route.size() && nodeViewSeen(route[route_index])) {
      passOver(t, route[route_index], "already seen");
      ++route_index;
    }
  }

  // Whether nothing unseen is left in the view from a node's look-out point (the view is kept
  // for the node being driven to, whose coverage is asked after every frame).
  bool nodeViewSeen(int node) {
    if (!goal_view || goal_view_node != node) {
      goal_view = coverage->viewFrom(lookout(node));
      goal_view_node = node;
    }
    return coverage->unseenBearings(*goal_view).empty();
  }

  void passOver(double t, int node, const std::string& when) {
    nodes[node].passed = true;
    ++counters.nodes_passed;
    addEvent(t, "node " + std::to_string(node) + " at " + pointText(nodes[node].position) +
                    ": everything in its view " + when + ": passed over");
  }

  // mission.fetch_on_the_way: of the marbles worth fetching, those whose cheapest place in the
  // rest of the route (geodesic detour: before the next node, between two later nodes, or
  // after the last) is before the next node; the cheapest of them, -1 if none. here_to_next_m:
  // the way to the next node when known (the path being followed), else its geodesic.
  int marbleToFetchNow(Point2 here, std::optional<double> here_to_next_m) {
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    const std::vector<int> candidates = ledger.fetchable(mapped);
    if (candidates.empty() || route_index >= route.size()) return -1;
    std::vector<Point2> stops{here};
    for (std::size_t k = route_index; k < route.size(); ++k) stops.push_back(lookout(route[k]));
    const double here_next =
        here_to_next_m ? *here_to_next_m : geodesic->distancesFrom(here, {stops[1]})[0];
    int best = -1;
    double best_detour = std::numeric_limits<double>::infinity();
    for (int m : candidates) {
      const std::vector<double> d = geodesic->distancesFrom(mapped[m].position, stops);
      if (!std::isfinite(d[0]) || !std::isfinite(d[1])) continue;  // left for the route's end
      const double now = d[0] + d[1] - (std::isfinite(here_next) ? here_next : d[0] + d[1]);
      double later = d.back();  // after the last node
      for (std::size_t k = 2; k < stops.size(); ++k)
        later = std::min(later, d[k - 1] + d[k] - route_legs_m[route_index + k - 1]);
      if (now <= later && now < best_detour) best = m, best_detour = now;
    }
    return best;
  }

  void setPhase(double t, MissionPhase next) {
    camera.phaseChange(t, phase, next);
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
    if (isLost(belief) && phase != MissionPhase::kRelocalize) stopToRelocalize(t, belief);
    if (blocked && !isLost(belief)) takeBackSeenThrough(t, belief, scan);
    if (doorway_watch && !isLost(belief)) watchDoorways(t, belief, scan);
    if (rules().reject_unround_marbles && marble_map && !isLost(belief))
      rejectUnroundMarbles(t, belief, scan);
    switch (phase) {
      case MissionPhase::kRelocalize:
        return relocalize(t, belief);
      case MissionPhase::kBackOff:
        return backOff(t, belief);
      case MissionPhase::kWaitForPassage:
        return waitForPassage(t, belief, scan);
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
    return belief.lost || !(belief.position_sd_m <= rules().lost_position_sd_m);
  }

  void stopToRelocalize(double t, const PoseBelief& belief) {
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

  VelocityCommand relocalize(double t, const PoseBelief& belief) {
    const bool settled = !belief.lost && belief.position_sd_m <=
                                             rules().settled_sd_share * rules().lost_position_sd_m;
    const bool timed_out = t - relocalize_since > rules().relocalize_timeout_s;
    if (!settled && !timed_out) return {0.0, rules().relocalize_turn_rate_rad_s};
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

  // A round robot turning on the spot touches nothing new; reversing blind (the lidar does not
  // see behind) could.
  VelocityCommand backOff(double t, const PoseBelief& belief) {
    const double error = angleDifference(backoff_heading, belief.pose.theta);
    if (t < backoff_until && std::abs(error) > rules().backoff_heading_tolerance_rad)
      return {0.0, std::clamp(setup.control.heading_gain * error, -setup.robot.max_turn_rate_rad_s,
                              setup.robot.max_turn_rate_rad_s)};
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
    const double step = angleDifference(belief.pose.theta, last_heading);
    last_heading = belief.pose.theta;
    look_turned += std::abs(step);
    if (look_view) return viewTurn(t, belief, step);
    if (look_turned < degToRad(rules().look_turn_deg)) return {0.0, rules().look_turn_rate_rad_s};
    advance(t, belief);
    return {};
  }

  // The unseen places of the node's view as turns from the heading `theta`, ending as near
  // the way to the next node as the turn allows.
  mission_detail::CoveringTurn planViewTurn(double theta) {
    std::vector<double> relative = coverage->unseenBearings(*look_view);
    for (double& bearing : relative) bearing = angleDifference(bearing, theta);
    std::optional<double> next;
    if (route_index < route.size()) {
      const Point2 to = lookout(route[route_index]);
      next =
          angleDifference(std::atan2(to.y - look_view->point.y, to.x - look_view->point.x), theta);
    }
    return mission_detail::smallestCoveringTurn(
        relative, view_options.half_fov_rad, next,
        rules().look_turn_rate_rad_s / setup.robot.max_turn_rate_rad_s);
  }

  // mission.view_turns: turn the planned parts, replanned after each frame (what it covered
  // needs no turn); done when nothing is left, or after a whole turn (the coverage is then no
  // better from here).
  VelocityCommand viewTurn(double t, const PoseBelief& belief, double step) {
    if (look_replan) {
      look_plan = planViewTurn(belief.pose.theta);
      look_part = 0;
      look_part_turned = 0.0;
      look_replan = false;
    } else {
      const double part = look_part == 0 ? look_plan.first_rad : look_plan.second_rad;
      look_part_turned += part >= 0 ? step : -step;
    }
    if (look_part == 0 && look_part_turned >= std::abs(look_plan.first_rad) &&
        look_plan.second_rad != 0.0)
      look_part = 1, look_part_turned = 0.0;
    const double part = look_part == 0 ? look_plan.first_rad : look_plan.second_rad;
    const bool done = part == 0.0 || look_part_turned >= std::abs(part) ||
                      look_turned >= 2.0 * kPi + setup.camera.hfov_rad;
    if (!done) return {0.0, std::copysign(rules().look_turn_rate_rad_s, part)};
    look_view.reset();
    advance(t, belief);
    return {};
  }

  void arrived(double t, const PoseBelief& belief) {
    if (goal_kind == GoalKind::kNode) {
      nodes[goal_id].visited = true;
      ++route_index;
      goal_kind = GoalKind::kNone;
      if (coverage && rules().view_turns) {
        look_view = coverage->viewFrom({belief.pose.x, belief.pose.y});
        look_turned = 0.0;
        last_heading = belief.pose.theta;
        look_replan = true;
        if (planViewTurn(belief.pose.theta).totalRad() > 0.0) {
          setPhase(t, MissionPhase::kLookAround);
          return;
        }
        look_view.reset();
        ++counters.view_turns_skipped;
      } else if (rules().look_turn_deg > 0) {
        look_turned = 0.0;
        last_heading = belief.pose.theta;
        setPhase(t, MissionPhase::kLookAround);
        return;
      }
    } else if (goal_kind == GoalKind::kMarble) {
      ledger.markDone(marble_map->marbles(), goal_id);
      countFetched();
      goal_kind = GoalKind::kNone;
    }
    advance(t, belief);
  }

  void countFetched() {
    ++counters.fetched_marbles;
    if (route_index < route.size()) ++counters.fetched_on_the_way;
  }

  bool stuck(double t, const Pose2& pose) {
    progress.push_back({t, {pose.x, pose.y}});
    while (progress.size() > 2 && t - progress[1].first >= rules().stuck_window_s)
      progress.pop_front();
    if (t - progress.front().first < rules().stuck_window_s) return false;
    return distance(progress.front().second, Point2{pose.x, pose.y}) < rules().stuck_distance_m;
  }

  VelocityCommand drive(double t, const PoseBelief& belief, const LaserScan& scan) {
    if (settle_until >= 0.0) {  // a goal changed mid-leg: stopped first, then the new leg
      if (t < settle_until) return {};
      settle_until = -1.0;
      const int marble = std::exchange(settle_marble, -1);
      if (marble >= 0 && marble_map && ledger.task(marble) == mission_detail::MarbleTask::kPending)
        startGoal(t, belief, GoalKind::kMarble, marble, marble_map->marbles()[marble].position);
      else
        advance(t, belief);
      return {};
    }
    if (goal_kind == GoalKind::kNone) {  // the marble was reported collected on the way
      advance(t, belief);
      return {};
    }
    const Point2 here{belief.pose.x, belief.pose.y};
    if (view_changed && goal_kind == GoalKind::kNode && rules().skip_seen_nodes) {
      view_changed = false;
      if (nodeViewSeen(goal_id)) {  // seen on the way: the rest of the leg is not needed
        passOver(t, goal_id, "seen on the way");
        ++route_index;
        goal_kind = GoalKind::kNone;
        settle_until = t + rules().switch_settle_s;
        return {};
      }
    }
    if (reconsider_fetch && goal_kind == GoalKind::kNode) {
      reconsider_fetch = false;
      const int marble = marbleToFetchNow(here, follower.remainingDistance());
      if (marble >= 0) {
        addEvent(t, "marble at " + pointText(marble_map->marbles()[marble].position) +
                        " mapped on the way: fetching it before node " + std::to_string(goal_id));
        goal_kind = GoalKind::kNone;
        settle_marble = marble;
        settle_until = t + rules().switch_settle_s;
        return {};
      }
    }
    if (blocked && passageFoundBlocked(t, belief, scan)) return {};
    const bool at_marble =
        goal_kind == GoalKind::kMarble && distance(here, goal_point) < rules().fetch_reach_m;
    VelocityCommand command = follower.command(belief.pose);
    if (at_marble || follower.status() == FollowerStatus::kArrived) {
      arrived(t, belief);
      return {};
    }
    if (stuck(t, belief.pose)) {
      ++counters.stuck_backoffs;
      addEvent(t, "stuck near " + pointText(here) + ": turning to open space and replanning");
      if (blocked && rules().mark_when_stuck) markWhatHeldTheRobot(t, belief, scan);
      backoff_until = t + rules().backoff_s;
      backoff_heading = belief.pose.theta + mostOpenBearing(clippedAtMappedWalls(scan, belief.pose),
                                                            rules().backoff_open_half_window_beams);
      phase = MissionPhase::kBackOff;
      progress.clear();
      return {};
    }
    if (rules().near_wall_margin_m > 0.0) command = slowNearWalls(command, here);
    if (avoidance) command = shapeWithAvoidance(command, belief, scan);
    return command;
  }

  // mission.blocked_passages: whether the lidar confirmed a passage closed across the path ahead
  // on this scan; if so it is marked in the planning map and the goal replanned (or given up).
  bool passageFoundBlocked(double t, const PoseBelief& belief, const LaserScan& scan) {
    const std::vector<Point2>& path = follower.path();
    const double progress = pathLength(path) - follower.remainingDistance();
    const std::vector<Point2> ahead = mission_detail::pathSamplesAhead(
        path, progress, rules().blocked_look_ahead_m, kPassageSampleStepM);
    // maskedMarbles is every pending marble unless mask_only_round_marbles is on.
    const std::vector<Point2> pending = !marble_map ? std::vector<Point2>{}
                                        : rules().blocked_spare_masked_only
                                            ? maskedMarbles({belief.pose.x, belief.pose.y})
                                            : ledger.pendingPositions(marble_map->marbles());
    const std::optional<BlockedPassage> found =
        blocked->observe(t, scan, belief.pose, ahead, pending);
    if (!found) return false;
    makeLegPlanner();
    if (!keepsTheWayToStart(
            t, belief, *found,
            "returns the map does not explain across the path at " + pointText(found->middle())))
      return false;
    std::ostringstream text;
    text.precision(3);
    ++counters.passages_blocked;
    text << "passage blocked at " << pointText(found->middle()) << ": " << found->returns
         << " lidar returns the map does not explain across the path, " << found->width()
         << " m wide, there for " << rules().blocked_persist_s
         << " s (a closed door, a box): marked in the planning map (" << found->cells_marked
         << " cells), replanning";
    addEvent(t, text.str());
    goal_attempts = 0;
    startGoal(t, belief, goal_kind, goal_id, goal_point);
    return true;
  }

  // The robot came from its start through the world: marks that cut it off from there are
  // wrong (or leave a gap narrower than the planner's clearance), whatever they look like.
  // The new blockage (just marked, the leg planner remade) is what the lidar sees now; the older
  // ones (someone who has walked on while out of sight) are forgotten first, and found again
  // where they still are. Returns whether the new one stays marked; `what` names it.
  bool keepsTheWayToStart(double t, const PoseBelief& belief, const BlockedPassage& found,
                          const std::string& what) {
    const Point2 here{belief.pose.x, belief.pose.y};
    if (!legs->plan(here, start_point).path && blocked->passages().size() > 1) {
      const int forgotten = blocked->forgetAllButLast();
      makeLegPlanner();
      addEvent(t, "the blockage at " + pointText(found.middle()) + " and the " +
                      std::to_string(forgotten) +
                      " marked before would cut the robot off from its start: those " +
                      "forgotten");
    }
    if (legs->plan(here, start_point).path) return true;
    blocked->undoLast();
    makeLegPlanner();
    addEvent(t, what + " not marked blocked: the marks would cut the robot off from its start");
    return false;
  }

  // mission.mark_when_stuck: the returns the planning map does not explain within
  // kStuckMarkReachM of the robot's hull, less those of the pending marbles, are marked
  // as one blockage; the leg replanned after the back-off then keeps its clearance from them.
  void markWhatHeldTheRobot(double t, const PoseBelief& belief, const LaserScan& scan) {
    const Point2 here{belief.pose.x, belief.pose.y};
    const std::vector<Point2> returns = unexplainedReturnsNear(belief, scan, here);
    if (static_cast<int>(returns.size()) < rules().blocked_min_returns) return;
    std::vector<CellIndex> cells;
    for (const Point2& p : returns) {
      const CellIndex c = blocked->grid().worldToCell(p);
      if (std::find(cells.begin(), cells.end(), c) == cells.end()) cells.push_back(c);
    }
    const auto [a, b] = mission_detail::farthestPair(returns);
    const std::optional<BlockedPassage> found = blocked->markCells(t, cells, a, b);
    if (!found) return;
    makeLegPlanner();
    const std::string what = "what held the robot at " + pointText(found->middle()) + ",";
    if (!keepsTheWayToStart(t, belief, *found, what)) return;
    ++counters.passages_blocked;
    ++counters.stuck_marked;
    addEvent(t, "stuck beside " + std::to_string(returns.size()) +
                    " lidar returns the map does not explain, round " + pointText(found->middle()) +
                    ": marked in the planning map (" + std::to_string(found->cells_marked) +
                    " cells) before replanning");
  }

  // The endpoints of `scan` within kStuckMarkReachM of the robot's hull at `here` that the
  // planning map does not explain (farther than blocked_min_map_distance_m from its walls and
  // marks) and that lie off every pending marble (world m): one marked would be unreachable,
  // and one not judged round yet may well be a marble.
  std::vector<Point2> unexplainedReturnsNear(const PoseBelief& belief, const LaserScan& scan,
                                             Point2 here) const {
    const Pose2 scanner = belief.pose.compose(scan.mount);
    const double reach = setup.robot.radius_m + kStuckMarkReachM;
    const double mask = setup.vision.marble_radius_m + rules().marble_mask_margin_m;
    const std::vector<Point2> pending =
        marble_map ? ledger.pendingPositions(marble_map->marbles()) : std::vector<Point2>{};
    std::vector<Point2> near;
    for (const Point2& p : returnsOffTheMap(scan, scanner, here, reach)) {
      const auto on_marble = [&](Point2 m) { return distance(p, m) <= mask; };
      if (std::none_of(pending.begin(), pending.end(), on_marble)) near.push_back(p);
    }
    return near;
  }

  // The endpoints of `scan`'s beams from `scanner` (world pose; max-range readings left out:
  // dropouts) within within_m of `at` that lie farther than blocked_min_map_distance_m from the
  // planning map's walls and marks: the returns near `at` the map does not explain (world m).
  std::vector<Point2> returnsOffTheMap(const LaserScan& scan, const Pose2& scanner, Point2 at,
                                       double within_m) const {
    const DistanceField& walls = planningField();
    std::vector<Point2> near;
    for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
      const double range = scan.ranges[k];
      if (!std::isfinite(range) || range >= scan.range_max_m) continue;
      const double a = scanner.theta + scan.beamAngle(k);
      const Point2 p{scanner.x + range * std::cos(a), scanner.y + range * std::sin(a)};
      if (distance(p, at) > within_m) continue;
      if (walls.atWorld(p) < rules().blocked_min_map_distance_m) continue;  // the map's
      near.push_back(p);
    }
    return near;
  }

  // mission.watch_doorways: the map's doorways the lidar now confirms closed are marked blocked;
  // a leg whose path ahead goes through one is replanned.
  void watchDoorways(double t, const PoseBelief& belief, const LaserScan& scan) {
    for (std::size_t i : doorway_watch->observe(t, scan, belief.pose, blocked->grid()))
      markDoorwayClosed(t, belief, doorway_watch->doorways()[i]);
  }

  void markDoorwayClosed(double t, const PoseBelief& belief, const Doorway& door) {
    const std::optional<BlockedPassage> found = blocked->markCells(t, door.cells, door.a, door.b);
    if (!found) return;
    makeLegPlanner();
    const std::string what = "doorway at " + pointText(door.middle()) + " seen closed,";
    if (!keepsTheWayToStart(t, belief, *found, what)) return;
    ++counters.passages_blocked;
    ++counters.doorways_seen_closed;
    std::ostringstream text;
    text.precision(3);
    text << "doorway at " << pointText(door.middle())
         << " seen closed: the lidar beams through its " << distance(door.a, door.b)
         << " m opening end at it (a closed door): marked in the "
         << "planning map (" << found->cells_marked << " cells)";
    const bool through = pathAheadCrosses();
    if (through) text << ", and the leg that led through it replanned";
    addEvent(t, text.str());
    if (!through) return;
    goal_attempts = 0;
    startGoal(t, belief, goal_kind, goal_id, goal_point);
  }

  // Whether the path being followed, from the robot on, now passes closer to a wall of the
  // planning map than the robot's radius (through a passage just marked).
  bool pathAheadCrosses() const {
    if ((phase != MissionPhase::kDriveToNode && phase != MissionPhase::kFetchMarble) ||
        goal_kind == GoalKind::kNone)
      return false;
    const std::vector<Point2>& path = follower.path();
    const double progress = pathLength(path) - follower.remainingDistance();
    for (const Point2& p : mission_detail::pathSamplesAhead(
             path, progress, follower.remainingDistance(), kPassageSampleStepM))
      if (planningField().atWorld(p) < setup.robot.radius_m) return true;
    return false;
  }

  // mission.reject_unround_marbles: each pending marble near enough to the scanner is checked
  // against its lidar returns; one whose returns are not round scan after scan is not a marble.
  void rejectUnroundMarbles(double t, const PoseBelief& belief, const LaserScan& scan) {
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    ledger.track(mapped);
    const Pose2 scanner = belief.pose.compose(scan.mount);
    for (std::size_t i = 0; i < mapped.size(); ++i) {
      if (ledger.task(i) != mission_detail::MarbleTask::kPending) continue;
      const std::optional<RoundVerdict> round = returnsRound(scan, scanner, mapped[i].position);
      if (!round) continue;  // cannot tell from here
      const int marble = static_cast<int>(i);
      if (round->round) {
        const double tight_rms = rules().round_fit_max_rms_m;
        ledger.round(marble, tight_rms <= 0.0 || round->fit_rms_m <= tight_rms,
                     rules().reject_unround_leak);
        continue;
      }
      if (ledger.addUnround(marble) < rules().reject_unround_scans) continue;
      ledger.reject(marble);
      if (blocked) blocked->notAMarble(mapped[i].position);
      ++counters.marbles_rejected;
      const std::string verdict = rules().see_through_search_m > 0.0
                                      ? "round, or the lidar sees through where it would stand,"
                                      : "round";
      addEvent(t, "marble at " + pointText(mapped[i].position) + ": its lidar returns are not " +
                      verdict + " on " + std::to_string(rules().reject_unround_scans) +
                      " scans in a row: dropped from the marble map, not a marble");
      if (goal_kind == GoalKind::kMarble && goal_id == marble) goal_kind = GoalKind::kNone;
    }
  }

  // Whether the returns of `scan` (from `scanner`) near a marble at `at` (world m) lie on its
  // surface, kRoundCheckMinShare of them within kRoundCheckSurfaceM of its radius from `at` (a
  // share, not a fit: mixed pixels and spurious returns are outliers); empty when the scanner is
  // too far or too close, or too few returns (the map's walls left out) are near it.
  // The centre of the circle the returns near a mapped marble lie on (Kasa's fit, then again on
  // the returns within kRoundCheckSurfaceM of that circle: mixed pixels and a neighbour's
  // returns left out), when its radius is the marble's (within blocked_marble_radius_tolerance_m);
  // else the mapped position `at`.
  Point2 returnsCentre(const std::vector<Point2>& near, Point2 at) const {
    const double r = setup.vision.marble_radius_m;
    const double tolerance = rules().blocked_marble_radius_tolerance_m;
    std::optional<mission_detail::CircleFit> fit = mission_detail::fitCircle(near);
    if (!fit) return at;
    std::vector<Point2> close;
    for (const Point2& p : near)
      if (std::abs(distance(p, fit->centre) - fit->radius_m) <= kRoundCheckSurfaceM)
        close.push_back(p);
    if (static_cast<int>(close.size()) < kRoundCheckMinReturns || !longArc(close)) return at;
    fit = mission_detail::fitCircle(close);
    if (!fit || std::abs(fit->radius_m - r) > tolerance ||
        distance(fit->centre, at) > kReturnsCentreMaxOffsetM)
      return at;
    return fit->centre;
  }

  // Whether points span kRoundCheckMinChordM: on a shorter arc a circle's radius is not
  // determined (and a straight face lies within the surface margin of it).
  static bool longArc(const std::vector<Point2>& points) {
    const auto [a, b] = mission_detail::farthestPair(points);
    return distance(a, b) >= kRoundCheckMinChordM;
  }

  // mission.see_through_search_m: the marble's place is judged with the see-through check's
  // slack and beam count.
  mission_detail::MarblePlaceOptions marblePlaceOptions() const {
    mission_detail::MarblePlaceOptions o;
    o.marble_radius_m = setup.vision.marble_radius_m;
    o.slack_m = kSeeThroughSlackM;
    o.min_beams = kSeeThroughMinBeams;
    return o;
  }

  std::optional<RoundVerdict> returnsRound(const LaserScan& scan, const Pose2& scanner,
                                           Point2 at) const {
    const double r = setup.vision.marble_radius_m;
    const double d = distance(Point2{scanner.x, scanner.y}, at);
    if (d > kRoundCheckRangeM) return std::nullopt;
    // mission.see_through_search_m needs no returns on the marble, so it judges from close by
    // too: the camera maps a small red thing as a marble when the robot is already near it.
    if (mission_detail::noMarblePlaceFits(scan, scanner, at, rules().see_through_search_m,
                                          marblePlaceOptions()))
      return RoundVerdict{};
    if (d < r + kRoundCheckNearM) return std::nullopt;
    const std::vector<Point2> near = returnsOffTheMap(scan, scanner, at, r + kRoundCheckNearM);
    // The marble map's position is a few camera sightings: up to 0.3 m off. The returns' own
    // circle, when it is of the marble's radius, says where the surface is.
    const bool enough = static_cast<int>(near.size()) >= kRoundCheckMinReturns;
    const Point2 centre = enough ? returnsCentre(near, at) : at;
    if (mission_detail::beamsSeeingThrough(scan, scanner, centre, r - kSeeThroughMarginM,
                                           kSeeThroughSlackM) >= kSeeThroughMinBeams)
      return RoundVerdict{};
    if (!enough) return std::nullopt;
    std::vector<Point2> on_surface;
    for (const Point2& p : near)
      if (std::abs(distance(p, centre) - r) <= kRoundCheckSurfaceM) on_surface.push_back(p);
    if (static_cast<double>(on_surface.size()) < kRoundCheckMinShare * near.size())
      return RoundVerdict{};
    // Those on the surface are a circle of the marble's radius, not the face of something smaller
    // (a red cylinder taken for a marble is mapped beyond its centre, its face near the radius);
    // from a short arc that cannot be told (a marble beside a wall shows a sliver).
    if (!longArc(on_surface)) return std::nullopt;
    const std::optional<mission_detail::CircleFit> fit = mission_detail::fitCircle(on_surface);
    if (fit && std::abs(fit->radius_m - r) > rules().blocked_marble_radius_tolerance_m) {
      // With round_fit_max_rms_m, a close fit of another radius to an arc too short to tell the
      // radius by is no verdict; a loose one says the returns are not a circle at all.
      const double max_rms = rules().round_fit_max_rms_m;
      const auto [a, b] = mission_detail::farthestPair(on_surface);
      if (max_rms > 0.0 && distance(a, b) < kRadiusVerdictMinChordM && fit->rms_m <= max_rms)
        return std::nullopt;
      return RoundVerdict{};
    }
    return RoundVerdict{true, fit ? fit->rms_m : std::numeric_limits<double>::infinity()};
  }

  // mission.blocked_passages: blockages the lidar now sees through (someone who stood in the way)
  // are taken back; the leg being followed keeps its path (it was planned round them).
  void takeBackSeenThrough(double t, const PoseBelief& belief, const LaserScan& scan) {
    const std::vector<BlockedPassage> cleared = blocked->clearSeenThrough(scan, belief.pose);
    if (cleared.empty()) return;
    passage_taken_back = true;
    for (const BlockedPassage& p : cleared)
      addEvent(t, "blockage at " + pointText(p.middle()) +
                      " seen through: no longer marked in the planning map");
    makeLegPlanner();
  }

  // Fuzzy avoidance takes over when something close ahead is not explained by the map
  // (avoidance_gate.h); the mapped marbles still to fetch are masked from its scan.
  // mission.near_wall_margin_m: near a wall of the planning map the command is slowed to
  // near_wall_speed_m_s; the turn rate scales with it, so the arc (the pursuit's curvature) stays.
  VelocityCommand slowNearWalls(const VelocityCommand& command, Point2 here) const {
    const double slow = rules().near_wall_speed_m_s;
    if (command.speed_m_s <= slow ||
        planningField().atWorld(here) >= setup.robot.radius_m + rules().near_wall_margin_m)
      return command;
    const double share = slow / command.speed_m_s;
    return {slow, command.turn_rate_rad_s * share};
  }

  // mission.avoidance_on_spot_turns false: a turn on the spot is left as it is. A round robot
  // turning in place touches nothing new, while the gate, whose sector and corridor sweep with
  // the heading, engages on whatever stands beside it and turns it back, over and over (the
  // wedged runs of issue #19).
  VelocityCommand shapeWithAvoidance(const VelocityCommand& follow, const PoseBelief& belief,
                                     const LaserScan& scan) {
    if (!rules().avoidance_on_spot_turns && follow.speed_m_s <= 0.0) return follow;
    // Something beyond the end of the path is not in the way.
    const double goal_range = follower.remainingDistance() + setup.robot.radius_m;
    if (!gate.engage(scan, belief.pose, maskedMarbles({belief.pose.x, belief.pose.y}), goal_range))
      return rules().slow_for_unexplained_m > 0.0 ? slowForUnexplained(follow, belief, goal_range)
                                                  : follow;
    ++counters.avoidance_ticks;
    return avoidance->decide(clippedAtMappedWalls(gate.maskedScan(), belief.pose),
                             follower.lookaheadBearing());
  }

  // mission.slow_for_unexplained_m: at most the speed v with v^2 = 2 decel (d - radius -
  // margin), d the nearest unexplained return in the corridor ahead (the masked scan of the
  // gate's last call, up to the path's end), so the robot can stop the margin short of touching
  // it, where avoidance takes over; the turn rate scales with the speed, so the arc stays. It
  // creeps on at kCreepM_S rather than stop short of avoidance's reach.
  VelocityCommand slowForUnexplained(const VelocityCommand& follow, const PoseBelief& belief,
                                     double goal_range) {
    constexpr double kCreepM_S = 0.05;
    const double decel = setup.control.decel_m_s2;
    const double stop_at = setup.robot.radius_m + rules().slow_for_unexplained_m;
    const double reach = stop_at + follow.speed_m_s * follow.speed_m_s / (2.0 * decel);
    const std::optional<double> nearest = gate.nearestUnexplainedAhead(
        belief.pose, setup.robot.radius_m + rules().avoidance_corridor_margin_m,
        std::min(reach, goal_range));
    if (!nearest) return follow;
    const double v =
        std::max(kCreepM_S, std::sqrt(2.0 * decel * std::max(0.0, *nearest - stop_at)));
    if (v >= follow.speed_m_s) return follow;
    ++counters.slowed_for_unexplained_ticks;
    return {v, follow.turn_rate_rad_s * v / follow.speed_m_s};
  }

  // The mapped marbles avoidance leaves out of its scan (the robot at `here`): those still to
  // fetch, or with mission.mask_only_round_marbles the goal marble and those the lidar found
  // round (and with mission.unmask_doubted_goal the goal only while the lidar does not doubt
  // it; with mission.goal_round_proof_within_m, near it, only when the lidar found it round).
  std::vector<Point2> maskedMarbles(Point2 here) const {
    if (!marble_map) return {};
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    if (!rules().reject_unround_marbles || !rules().mask_only_round_marbles)
      return ledger.pendingPositions(mapped);
    std::vector<Point2> masked;
    for (std::size_t i = 0; i < mapped.size(); ++i) {
      const bool goal = goal_kind == GoalKind::kMarble && goal_id == static_cast<int>(i);
      const bool near_goal =
          goal && rules().goal_round_proof_within_m > 0.0 &&
          distance(here, mapped[i].position) <= rules().goal_round_proof_within_m;
      const bool masked_goal =
          goal && !near_goal && !(rules().unmask_doubted_goal && ledger.doubted(i));
      if (ledger.task(i) == mission_detail::MarbleTask::kPending &&
          (masked_goal || ledger.judgedRound(i, rules().round_fit_max_rms_m > 0.0)))
        masked.push_back(mapped[i].position);
    }
    return masked;
  }

  // The scan with every beam that reads past a wall of the planning map (by more than the
  // unexplained margin) cut at that wall: what the lidar does not see, such as glass, is still
  // there. Elsewhere the scan is left as it is.
  LaserScan clippedAtMappedWalls(const LaserScan& scan, const Pose2& pose) const {
    LaserScan clipped = scan;
    const Pose2 scanner = pose.compose(scan.mount);
    for (std::size_t i = 0; i < clipped.ranges.size(); ++i) {
      const std::optional<double> wall =
          castRayOnGrid(planningGrid(), {scanner.x, scanner.y}, scanner.theta + scan.beamAngle(i),
                        scan.range_max_m);
      const double r = clipped.ranges[i];
      if (wall && !(r <= *wall + rules().avoidance_unexplained_m)) clipped.ranges[i] = *wall;
    }
    return clipped;
  }

  // ---- sensors ----

  void collectorTriggered(double t, const PoseBelief& belief) {
    ++counters.collector_triggers;
    if (setup.known_marbles > 0 && counters.collector_triggers >= setup.known_marbles &&
        phase != MissionPhase::kDone) {
      setPhase(t, MissionPhase::kDone);
      addEvent(t, "all " + std::to_string(setup.known_marbles) +
                      " marbles the robot was told of collected: mission complete");
    }
    if (!marble_map) return;
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    // Touching means centres robot_r + marble_r apart; marbles' centres are far further apart
    // than the allowance made here for the estimate's error.
    const double reach =
        setup.robot.radius_m + setup.vision.marble_radius_m + rules().collector_reach_allowance_m;
    const int best = ledger.collectorMatch(mapped, {belief.pose.x, belief.pose.y}, reach);
    if (best < 0) return;
    ledger.markDone(mapped, best);
    if (goal_kind == GoalKind::kMarble && goal_id == best) {
      countFetched();
      goal_kind = GoalKind::kNone;  // drive() moves on at the next decision
    }
  }

  // A marble counted collected (by the collector near it, or by reaching it) that the camera
  // keeps seeing is still there: fetch it again.
  void frameTaken(double t, const PoseBelief& belief, const std::vector<MarbleDetection>& kept) {
    camera.frameTaken(t, phase);
    ++counters.frames;
    if (!marble_map) return;
    if (coverage && !isLost(belief)) {
      const Pose2 camera_pose = belief.pose.compose({setup.camera.mount_x_m, 0.0, 0.0});
      coverage->markFrame(camera_pose, ledger.pendingPositions(marble_map->marbles()));
      if (look_view) coverage->dropFramed(*look_view, camera_pose);
      look_replan = look_view.has_value();
      view_changed = true;
    }
    const std::vector<MappedMarble>& mapped = marble_map->marbles();
    ledger.track(mapped);
    if (geodesic) {
      const std::size_t fetchable = ledger.fetchable(mapped).size();
      if (fetchable > fetchable_count) reconsider_fetch = true;
      fetchable_count = fetchable;
    }
    if (kept.empty()) return;
    for (int i : ledger.reopenSeenAgain(mapped))
      addEvent(t, "marble at " + pointText(mapped[i].position) +
                      " seen again after it was counted collected: fetching it");
  }

  const OccupancyGrid& grid;
  Point2 start_point;  ///< where the mission started (the start estimate)
  MissionSetup setup;
  MissionOptions options;
  DistanceField field;
  RoomDecomposition rooms;
  std::vector<int> route;
  std::string route_description;
  double route_length_m = 0.0;                  ///< geodesic, from the start through the route (m)
  std::vector<double> route_legs_m;             ///< geodesic, per leg of the route (m)
  std::vector<std::optional<Point2>> lookouts;  ///< per node, once asked for
  std::size_t route_index = 0;
  std::vector<NodeRecord> nodes;
  std::vector<std::vector<Point2>> outlines;
  std::vector<std::vector<Point2>> paths_driven;

  PathFollower follower;
  MarbleLedger ledger;
  AvoidanceGate gate;
  CameraSchedule camera;
  std::unique_ptr<BlockedPassages> blocked;     ///< mission.blocked_passages: the planning map
  std::unique_ptr<DoorwayWatch> doorway_watch;  ///< mission.watch_doorways
  std::unique_ptr<LegPlanner> legs;
  double planning_s_before = 0.0;  ///< wall seconds planned by the leg planners replaced
  std::vector<int> later_nodes;    ///< left for the route's end (behind a blockage)
  std::vector<int> later_marbles;
  std::map<std::pair<bool, int>, int> times_left_for_later;  ///< (node?, id): times left
  std::unique_ptr<FuzzyAvoidance> avoidance;
  mission_detail::ViewCoverageOptions view_options = viewCoverageOptions(setup);
  std::unique_ptr<ViewCoverage> coverage;  ///< view_turns, skip_seen_nodes
  std::unique_ptr<GeodesicGrid> geodesic;  ///< fetch_on_the_way: detours' lengths
  const MarbleMap* marble_map = nullptr;   // the robot's marble map (from each Perception)

  bool started = false;
  MissionPhase phase = MissionPhase::kDriveToNode;
  MissionPhase resume_phase = MissionPhase::kDriveToNode;
  GoalKind goal_kind = GoalKind::kNone;
  int goal_id = -1;
  Point2 goal_point{};
  int goal_attempts = 0;
  double look_turned = 0.0, last_heading = 0.0;
  std::optional<ViewFrom> look_view;  ///< view_turns: the node's view while turning there
  mission_detail::CoveringTurn look_plan;
  int look_part = 0;  ///< 0: look_plan's first part, 1: its second
  double look_part_turned = 0.0;
  bool look_replan = false;
  bool reconsider_fetch = false;      ///< fetch_on_the_way: a new marble is worth fetching
  bool view_changed = false;          ///< a frame was added to the coverage since the last check
  double settle_until = -1.0;         ///< a goal changed mid-leg: stopping until then (sim s)
  int settle_marble = -1;             ///< ... then fetching this marble (else advance)
  std::optional<ViewFrom> goal_view;  ///< skip_seen_nodes: the view from goal_view_node
  int goal_view_node = -1;
  std::size_t fetchable_count = 0;
  double backoff_until = 0.0;
  double wait_until = 0.0;          ///< kWaitForPassage ends then at the latest (sim s)
  bool passage_taken_back = false;  ///< a blockage was seen through since the wait began
  int passages_waited_for = 0;      ///< counters.passages_blocked when the robot last waited
  double backoff_heading = 0.0;
  double relocalize_since = 0.0;
  std::deque<std::pair<double, Point2>> progress;  // (t, estimate) per decision while driving

  std::vector<MissionEvent> events;
  MissionCounters counters;
};

Mission::Mission(const OccupancyGrid& grid, const MissionSetup& setup,
                 const MissionOptions& options, const Pose2& start_estimate)
    : Mission(grid, DistanceField(grid), setup, options, start_estimate) {}
Mission::Mission(const OccupancyGrid& grid, const DistanceField& field, const MissionSetup& setup,
                 const MissionOptions& options, const Pose2& start_estimate)
    : impl_(std::make_unique<Impl>(grid, field, setup, options, start_estimate)) {}
Mission::~Mission() = default;

std::optional<VelocityCommand> Mission::decide(const Perception& now) {
  impl_->marble_map = now.marbles;
  if (!now.scan) return std::nullopt;
  return impl_->decide(now.t_s, now.belief, *now.scan);
}
void Mission::collectorTriggered(const Perception& now) {
  impl_->marble_map = now.marbles;
  impl_->collectorTriggered(now.t_s, now.belief);
}
bool Mission::wantsFrame(double t_s) const {
  return impl_->camera.wantsFrame(t_s, impl_->phase);
}
bool Mission::trustsPose(const PoseBelief& belief) const {
  return !impl_->isLost(belief);
}
void Mission::frameTaken(const Perception& now, const std::vector<MarbleDetection>& kept) {
  impl_->marble_map = now.marbles;
  impl_->frameTaken(now.t_s, now.belief, kept);
}
bool Mission::marbleRejected(std::size_t index) const {
  return impl_->ledger.task(index) == mission_detail::MarbleTask::kRejected;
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
std::optional<double> Mission::timeLimitS() const {
  const MissionSetup& s = impl_->setup;
  // Half the cruise speed on average: corners, fetch trips and replans (measured on bigworld
  // and 10 generated office plans, the complete missions took 0.8-1.0 x this nominal time).
  const double driving_s = impl_->route_length_m / (0.5 * s.control.max_speed_m_s);
  const double look_s = degToRad(s.mission.look_turn_deg) / s.mission.look_turn_rate_rad_s;
  const double nominal_s = driving_s + static_cast<double>(impl_->route.size()) * look_s;
  return std::max(kDefaultTimeLimitS, s.mission.time_limit_factor * nominal_s);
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
double Mission::viewCoveredShare() const {
  return impl_->coverage ? impl_->coverage->coveredShare() : std::nan("");
}
double Mission::planningSeconds() const {
  return impl_->planning_s_before + impl_->legs->planningSeconds();
}
std::vector<PassageRecord> Mission::blockedPassages() const {
  std::vector<PassageRecord> records;
  if (impl_->blocked)
    for (const BlockedPassage& p : impl_->blocked->history()) records.push_back({p.t_s, p.a, p.b});
  return records;
}

}  // namespace marblebot
