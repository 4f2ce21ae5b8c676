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
// Failures are handled, never fatal: an unreachable goal is skipped after max_attempts plans,
// a lost estimate stops the robot to relocalize, a stuck robot backs off and replans, an OMPL
// failure falls back to the straight segment when it keeps the clearance. Every such decision
// is an event (time + one line) in the report.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct BgrImageView;
struct MappedMarble;
struct MarbleDetection;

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

/// What the robot believes about its pose (from its localization).
struct PoseBelief {
  Pose2 pose;
  double position_sd_m = 0.0;  ///< spread of the estimate (sqrt of the larger variance)
  double heading_sd_rad = 0.0;
  bool lost = false;  ///< the localizer says it is lost
};

enum class MissionPhase {
  kDriveToNode,
  kLookAround,
  kFetchMarble,
  kBackOff,
  kRelocalize,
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
  int frames = 0;
  int detections = 0;          ///< kept and added to the marble map
  int dropped_detections = 0;  ///< ruled out by the map (inside walls, partly hidden)
};

class Mission {
 public:
  /// Builds the plan: rooms, route, planners, follower, avoidance (loads its rules file as given:
  /// the caller resolves it), vision. Throws InputError on bad options.
  Mission(const OccupancyGrid& grid, const Config& config, const MissionOptions& options,
          const Pose2& start_estimate);
  ~Mission();
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// The next command, decided on each scan (the command rate is the lidar rate).
  VelocityCommand decide(double t_s, const PoseBelief& belief, const LaserScan& scan);
  /// The collector reported a marble picked up (a sensor of the robot: no identity given).
  void collectorTriggered(double t_s, const PoseBelief& belief);
  /// Whether a camera frame is due at t_s (the rate depends on the phase).
  bool wantsFrame(double t_s) const;
  /// A camera frame taken at t_s from the pose believed then.
  void addFrame(double t_s, const BgrImageView& frame, const PoseBelief& belief);

  bool finished() const;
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
  /// The path being followed now (empty when none).
  const std::vector<Point2>& currentPath() const;
  const std::vector<MappedMarble>& mappedMarbles() const;
  /// Indices into mappedMarbles() of those fetched or reported collected.
  std::vector<bool> marblesDone() const;
  /// The detections of the last camera frame (for the live view).
  const std::vector<MarbleDetection>& lastDetections() const;
  /// Wall seconds spent in the vision pipeline and in planning (profile).
  double visionSeconds() const;
  double planningSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marblebot
