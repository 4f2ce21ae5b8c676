#pragma once
// The mission (issue #8): the robot stack's behaviour, tying the modules together. Robot stack
// only: it is built from the map and the start estimate, and is fed the pose estimate, lidar
// scans, camera frames and the collector's trigger; it never sees ground truth.
//
// Plan: rooms are decomposed (rooms module) into viewpoint nodes; the route orders them
// (tsp / greedy, or the Q-learned order over groups of rooms); each leg is planned (OMPL or
// straight, with a wide clearance first) and followed (pure pursuit), with fuzzy avoidance
// taking over when the lidar sees something close ahead; at each node the robot turns on the
// spot while the camera looks around. Marbles seen are mapped (vision); after each look-around
// the robot fetches the mapped marbles near it, and the rest when the route is done.
// Issue #18's strategy changes, each a mission config key: turn at a node only as far as the
// unseen part of its view requires (view_turns), pass over nodes with nothing unseen in view
// (skip_seen_nodes), fetch each marble where it costs least in the rest of the route
// (fetch_on_the_way), and stop once the marbles the robot was told of are collected
// (marbles_known).
// Failures are handled, never fatal: an unreachable goal is skipped after max_attempts plans,
// a lost estimate stops the robot to relocalize, a stuck robot backs off and replans, an OMPL
// failure falls back to the straight segment when it keeps the clearance, and a passage the
// lidar finds closed (a door shut in the world, mission.blocked_passages) is marked in the
// mission's own planning map and the leg replanned. Every such decision is an event (time + one
// line) in the report.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/belief.h"
#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/mission/behaviour.h"

namespace marblebot {

enum class RouteMode { kTsp, kGreedy, kQLearn };
/// "tsp" | "greedy" | "qlearn"; throws InputError naming the flag otherwise.
RouteMode parseRouteMode(const std::string& text, const std::string& flag = "--route");

struct MissionOptions {
  RouteMode route = RouteMode::kTsp;
  bool ompl = true;       ///< false: straight segments (--planner straight)
  bool avoidance = true;  ///< fuzzy avoidance (--avoidance fuzzy)
  bool vision = true;     ///< camera frames -> marble map (--vision on)
  bool collect = true;    ///< drive to mapped marbles (--collect on)
};

enum class MissionPhase {
  kDriveToNode,
  kLookAround,
  kFetchMarble,
  kBackOff,
  kRelocalize,
  kWaitForPassage,  ///< no path once a blockage was marked: standing for it to clear
  kDone,
};
const char* missionPhaseName(MissionPhase phase);

struct MissionEvent {
  double t_s = 0.0;
  std::string text;
};

/// One room node as the mission saw it.
struct NodeRecord {
  int id = 0;
  Point2 position;
  bool visited = false;  ///< reached and looked around
  bool skipped = false;  ///< given up (unreachable)
  bool passed = false;   ///< passed over: its view was already seen (mission.skip_seen_nodes)
};

/// A passage the mission found closed (mission.blocked_passages): the straight run of lidar
/// returns it marked blocked in its planning map, from a to b (world m, the robot's estimate).
struct PassageRecord {
  double t_s = 0.0;
  Point2 a;
  Point2 b;
};

/// Counters for the report.
struct MissionCounters {
  int plans = 0;
  int plan_failures = 0;  ///< the wide and narrow planners both failed
  int straight_fallbacks = 0;
  int skipped_nodes = 0;
  int skipped_marbles = 0;
  int fetched_marbles = 0;     ///< reached a mapped marble
  int collector_triggers = 0;  ///< marbles the collector reported
  int stuck_backoffs = 0;
  int relocalizations = 0;
  int avoidance_ticks = 0;  ///< decisions where fuzzy avoidance shaped the command
  int decisions = 0;
  int frames = 0;              ///< camera frames taken (vision counts the detections)
  int nodes_passed = 0;        ///< mission.skip_seen_nodes: nodes with nothing unseen in view
  int view_turns_skipped = 0;  ///< mission.view_turns: nodes reached with nothing to turn for
  int fetched_on_the_way = 0;  ///< mission.fetch_on_the_way: marbles fetched before the route's end
  int passages_blocked = 0;    ///< mission.blocked_passages: passages marked blocked
  int doorways_seen_closed = 0;  ///< mission.watch_doorways: of those, doorways seen closed
  int marbles_rejected = 0;      ///< mission.reject_unround_marbles: dropped, not marbles
  int goals_left_for_later = 0;  ///< nodes and marbles behind a blockage, tried again at the end
  int slowed_for_unexplained_ticks = 0;  ///< mission.slow_for_unexplained_m: decisions slowed
  int stuck_marked = 0;  ///< mission.mark_when_stuck: of passages_blocked, what held the robot
};

/// The config sections the mission reads: none of the simulator's truth-side ones (sim,
/// motor, odometry, lidar, marbles). Filled from a run's Config by missionSetupFromConfig.
struct MissionSetup {
  RobotConfig robot;          ///< radius and turn-rate limit (the robot's nominal geometry)
  ControlConfig control;      ///< the path follower; the back-off's heading gain
  AvoidanceConfig avoidance;  ///< the fuzzy rules; the centre sector of the avoidance gate
  MissionConfig mission;
  RoomsConfig rooms;  ///< decomposition, route, and the planners' clearance margin
  PlanningConfig planning;
  CameraConfig camera;     ///< the camera's frame rate bounds the mission's
  VisionConfig vision;     ///< the marble radius (collector match, lidar mask)
  std::uint64_t seed = 1;  ///< the run's seed: route and Q-learning streams, OMPL's seed
  /// With mission.marbles_known, the number of marbles the robot is told of (marbles.count);
  /// 0: not told.
  int known_marbles = 0;
};
MissionSetup missionSetupFromConfig(const Config& config);

/// The mission as the episode's behaviour. Marbles come from the robot's own marble map
/// (Perception::marbles), fed by vision with the frames the mission asks for.
class Mission final : public Behaviour {
 public:
  /// Builds the plan: rooms, route, planners, follower, avoidance (loads its rules file as given:
  /// the caller resolves it). Throws InputError on bad options.
  Mission(const OccupancyGrid& grid, const MissionSetup& setup, const MissionOptions& options,
          const Pose2& start_estimate);
  /// Same, with the map's distance field already computed (`field` of `grid`).
  Mission(const OccupancyGrid& grid, const DistanceField& field, const MissionSetup& setup,
          const MissionOptions& options, const Pose2& start_estimate);
  ~Mission() override;
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// The next command, decided on each scan (the command rate is the lidar rate).
  std::optional<VelocityCommand> decide(const Perception& now) override;
  /// The collector reported a marble picked up (a sensor of the robot: no identity given).
  void collectorTriggered(const Perception& now) override;
  /// Whether a camera frame is due at t_s (the rate depends on the phase).
  bool wantsFrame(double t_s) const override;
  /// Frames from a lost or spread estimate (> mission.lost_position_sd_m) are not mapped.
  bool trustsPose(const PoseBelief& belief) const override;
  void frameTaken(const Perception& now, const std::vector<MarbleDetection>& kept) override;
  bool finished() const override;
  std::string finishReason() const override { return "mission_complete"; }
  /// mission.time_limit_factor x the route's nominal time (its geodesic length at half the
  /// follower's cruise speed, plus a look-around per node), at least kDefaultTimeLimitS: what
  /// the route needs, from the map and the plan only.
  std::optional<double> timeLimitS() const override;
  const std::vector<Point2>* currentPath() const override;
  std::string statusText() const override { return missionPhaseName(phase()); }

  MissionPhase phase() const;
  const std::vector<MissionEvent>& events() const;
  const MissionCounters& counters() const;
  const std::vector<NodeRecord>& nodes() const;
  /// The planned route as node ids in visiting order.
  const std::vector<int>& routeOrder() const;
  std::string routeDescription() const;
  /// Room cell outlines (world m), for the overview.
  const std::vector<std::vector<Point2>>& roomOutlines() const;
  /// Every path the mission planned and followed, in order (world m).
  const std::vector<std::vector<Point2>>& pathsDriven() const;
  /// Share of the places a marble fits that the camera covered (mission.view_turns or
  /// skip_seen_nodes; NaN without them).
  double viewCoveredShare() const;
  /// Wall seconds spent planning (profile).
  double planningSeconds() const;
  /// The passages marked blocked, in the order they were found (those taken back too).
  std::vector<PassageRecord> blockedPassages() const;
  /// Whether the marble map's marble `index` was dropped as not a marble
  /// (mission.reject_unround_marbles).
  bool marbleRejected(std::size_t index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marblebot
