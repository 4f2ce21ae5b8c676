#pragma once
// Run reports: summary.json, trajectory.csv, the TUM trajectories, marbles.csv and
// overview.png. Reports may read ground truth (they compare it with the robot's estimate);
// they take it as plain records, so this library does not depend on the simulator.
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

/// One row of trajectory.csv: truth, the robot's estimate and raw odometry (world frame).
struct TrajectorySample {
  double t_s = 0.0;
  Pose2 truth;
  Pose2 estimate;
  Pose2 odometry;                ///< odometry mapped into the world frame through the start pose
  double speed_m_s = 0.0;        ///< true forward speed
  double turn_rate_rad_s = 0.0;  ///< true turn rate
};

/// A marble as the report sees it: truth and (when mapped) the robot's estimate of it.
struct MarbleRecord {
  int id = 0;
  Point2 truth;
  bool collected = false;
  double collected_at_s = -1.0;
  bool mapped = false;
  Point2 mapped_position;
  double error_m = -1.0;  ///< |mapped - truth| when mapped
};

/// Error statistics of the estimate against the truth over a run.
struct LocalizationStats {
  double rmse_m = 0.0;
  double max_error_m = 0.0;
  double heading_rmse_deg = 0.0;
  std::uint64_t samples = 0;
};

/// Accumulates position and heading errors, one sample per call.
class LocalizationErrorAccumulator {
 public:
  void add(const Pose2& truth, const Pose2& estimate);
  LocalizationStats stats() const;

 private:
  double sum_sq_position_ = 0.0, sum_sq_heading_ = 0.0, max_error_ = 0.0;
  std::uint64_t samples_ = 0;
};

struct RunSummary {
  std::string version;
  std::uint64_t seed = 0;
  std::string map;
  /// The marblebot argument list that remakes this run alone ("marblebot", "run", ...; no
  /// --out): every option that changes what the run does.
  std::vector<std::string> command;
  double sim_time_s = 0.0;
  double time_limit_s = 0.0;  ///< the limit in force (sim.duration_s, or the mission's own)
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  std::uint64_t ticks = 0;
  int collisions = 0;
  double distance_m = 0.0;
  bool completed = false;
  std::string exit_reason;
  std::vector<std::pair<std::string, std::string>> modules;  ///< module -> mode in use
  int rooms_total = 0;
  int rooms_visited = 0;
  int rooms_passed = 0;  ///< nodes passed over, their view seen from elsewhere (issue #18)
  int marbles_total = 0;
  int marbles_mapped = 0;              ///< true marbles with a mapped marble matched to them
  int marbles_mapped_within_0_3m = 0;  ///< of those, mapped within 0.3 m (issue #8's tolerance)
  int marbles_false = -1;              ///< mapped marbles matching no true marble (-1: no vision)
  int marbles_collected = 0;
  double marble_position_error_m = -1.0;  ///< mean over mapped marbles; null when none
  std::string localization_mode;
  LocalizationStats localization;
  double odometry_final_error_m = 0.0;  ///< drift of raw odometry at the end
  std::vector<std::pair<std::string, double>> localization_filter;  ///< filter summary, if any
  std::string localization_status;  ///< filter status at the end, if any
  Pose2 start;
  std::vector<std::pair<std::string, double>> profile;  ///< phase -> wall seconds
  std::vector<std::pair<std::string, double>> world;    ///< sizes and counters of the world
  /// The realistic world's closed doors (ground truth): middle, whether a mark found it, and the
  /// scans on which the lidar saw its leaf (runner/observers.h, ClosedDoorSightings) with the
  /// nearest distance they were taken from (-1: never), whether the robot could come near it
  /// and how far the nearest route node the mission skipped as unreachable is; written as
  /// world.closed_doors only when there are any.
  struct ClosedDoorRecord {
    /// A skipped node this close to a door's middle (m) is of the part of the plan it shuts
    /// off: a door lies between two rooms, and a room's nodes are at most a few metres apart.
    static constexpr double kSkippedNodeNearM = 3.0;
    Point2 middle;
    bool found = false;
    int seen_scans = 0;
    double seen_from_m = -1.0;
    /// The world let the robot come within RunSummary::kDoorReachM of its middle (sim/
    /// world_changes.h, reachableDoors).
    bool reachable = true;
    double skipped_node_m = -1.0;  ///< nearest node the mission skipped (-1: none skipped)
    /// Handled with an event: found (the passage marked blocked, its event), or out of the
    /// robot's reach behind other closed doors with the mission's nodes there skipped, each
    /// with its event (issue #19).
    bool handled() const {
      return found || (!reachable && skipped_node_m >= 0.0 && skipped_node_m <= kSkippedNodeNearM);
    }
  };
  /// A closed door is within the robot's reach when a place it can get to is this close to the
  /// door's middle (m): standing in front of its leaf, the door in a wall up to 0.5 m thick.
  static constexpr double kDoorReachM = 1.0;
  /// A closed door counts as seen (world.realistic_closed_doors_seen) on this many scans: as many
  /// as the doorway watch needs to confirm one (src/mission/doorway_watch.h, min_closed_scans).
  static constexpr int kDoorSeenScans = 10;
  std::vector<ClosedDoorRecord> closed_doors;
  /// The realistic world's falsely mapped marbles (ground truth): where, and the nearest thing of
  /// the world there ("red box", "green sphere", "unmapped box", "marble", "none") and how far
  /// (m); written as marbles.false only when there are any.
  struct FalseMarbleRecord {
    Point2 at;
    std::string near;
    double near_m = 0.0;
  };
  std::vector<FalseMarbleRecord> false_marbles;
  bool has_mission = false;                             ///< a mission ran (not the wander)
  std::string route;                                    ///< the route planner's one line
  std::string mission_phase;                            ///< phase at the end
  std::vector<std::pair<std::string, double>> mission;  ///< mission counters
  std::vector<std::pair<double, std::string>> events;   ///< (sim s, what the mission decided)
  /// Against the oracle tour (runner/oracle_tour.h), missions only; NaN: not defined.
  std::vector<std::pair<std::string, double>> efficiency;
  std::vector<std::pair<double, Point2>>
      collision_log;  ///< (sim s, true robot centre) per collision
};

/// One figure of a summary's efficiency section by name; NaN when absent or not defined.
double efficiencyFigure(const RunSummary& summary, const std::string& name);
/// A number of the summary's world section by name (world.realistic_closed_doors, ...); NaN
/// when the summary has none (the clean world).
double worldFigure(const RunSummary& summary, const std::string& name);

/// Matches mapped marbles to true ones: repeatedly the closest remaining (mapped, true) pair
/// within gate_m. Fills mapped / mapped_position / error_m of `marbles`; returns the indices of
/// the mapped positions that matched nothing (false marbles).
std::vector<int> matchMappedMarbles(std::vector<MarbleRecord>& marbles,
                                    const std::vector<Point2>& mapped, double gate_m);

/// The figures of a summary.json the tables of eval mission use (version, seed, map,
/// command, completed, exit_reason, times, collisions, distance, rooms, marbles, localization
/// mode and errors); throws InputError naming `source` when it is not a summary.
RunSummary parseSummaryJson(const std::string& text, const std::string& source);
/// summary.json text (DESIGN.md keys). Wall-clock fields: wall_time_s, real_time_factor, profile.
std::string summaryJson(const RunSummary& summary);
/// trajectory.csv: t,x,y,theta,est_x,est_y,est_theta,odom_x,odom_y,odom_theta,v,omega
std::string trajectoryCsv(const std::vector<TrajectorySample>& samples);
/// TUM format "t x y z qx qy qz qw" of the truth or of the estimate.
std::string tumTrajectory(const std::vector<TrajectorySample>& samples, bool estimate);
/// The header line and one row of trajectory.csv (each with its newline).
extern const char* const kTrajectoryCsvHeader;
std::string trajectoryCsvRow(const TrajectorySample& sample);
/// The comment line and one row of a TUM file of the truth or of the estimate.
std::string tumHeader(bool estimate);
std::string tumRow(const TrajectorySample& sample, bool estimate);

/// trajectory.csv (and, when given paths, groundtruth.tum and estimate.tum) written row by row
/// as the run goes, through buffered streams: memory stays flat however long the run.
class TrajectoryFiles {
 public:
  /// Opens the files and writes their headers; an empty TUM path writes no TUM file. Throws
  /// RunError when a file cannot be opened.
  TrajectoryFiles(const std::string& csv_path, const std::string& truth_tum_path = "",
                  const std::string& estimate_tum_path = "");
  void add(const TrajectorySample& sample);
  /// Flushes and closes every file; throws RunError when a write failed.
  void close();

 private:
  struct File {
    std::string path;
    std::ofstream out;
  };
  File csv_, truth_tum_, estimate_tum_;
};

/// The true and the estimated path as overview.png draws them, kept while the run goes: their
/// pixel points at the overview's scale, each as its step from the point before (2 bytes while
/// the step is under 128 px, 9 bytes otherwise), and the first and last samples (the robot is
/// drawn there). A 24 sim-hour run at 10 rows a second keeps about 3.5 MB, where the samples
/// themselves would take 80 MB; the picture is exactly the one drawn from the samples.
class OverviewPath {
 public:
  OverviewPath(const OccupancyGrid& grid, int max_px);
  void add(const TrajectorySample& sample);
  std::size_t size() const { return count_; }
  const std::optional<TrajectorySample>& first() const { return first_; }
  const std::optional<TrajectorySample>& last() const { return last_; }
  /// The pixel points of the truth (false) or the estimate (true), in order.
  std::vector<std::pair<int, int>> pixels(bool estimate) const;
  /// Bytes held for the points (for the memory tests).
  std::size_t bytes() const { return truth_.steps.capacity() + estimate_.steps.capacity(); }

 private:
  struct Steps {
    std::vector<std::int8_t> steps;
    int x = 0, y = 0;
    void add(int px, int py, bool first);
    std::vector<std::pair<int, int>> decode() const;
  };
  const OccupancyGrid* grid_;
  double scale_;
  Steps truth_, estimate_;
  std::size_t count_ = 0;
  std::optional<TrajectorySample> first_, last_;
};

/// marbles.csv: id,x,y,collected,collected_at_s,mapped,mapped_x,mapped_y,error_m
std::string marblesCsv(const std::vector<MarbleRecord>& marbles);

struct OverviewContent {
  const OccupancyGrid* grid = nullptr;
  /// The paths: `path` if set (streamed runs), else `trajectory`.
  const std::vector<TrajectorySample>* trajectory = nullptr;
  const OverviewPath* path = nullptr;
  const std::vector<MarbleRecord>* marbles = nullptr;
  const std::vector<Point2>* collisions = nullptr;
  double marble_radius_m = 0.5;
  double robot_radius_m = 0.25;
  std::string title;
  // Optional (the mission's plan): room outlines, the route through the nodes (start first),
  // the nodes visited and skipped, and mapped marbles that match no true marble.
  const std::vector<std::vector<Point2>>* room_outlines = nullptr;
  const std::vector<Point2>* route = nullptr;
  const std::vector<Point2>* visited_nodes = nullptr;
  const std::vector<Point2>* skipped_nodes = nullptr;
  const std::vector<Point2>* false_marbles = nullptr;
  /// The true world where it is not the map (realistic profile): its walls drawn over the map's,
  /// olive where the world has a wall the map does not (unmapped boxes, moved obstacles,
  /// closed doors), pale blue where the map has one the world does not.
  const OccupancyGrid* world_grid = nullptr;
  /// The realistic world's people where they were at the end (world m), drawn as circles of
  /// person_radius_m; none in the clean profile (and then no legend entry).
  const std::vector<Point2>* people = nullptr;
  double person_radius_m = 0.25;
  /// With world_grid: the glass the lidar sees through (issue #19), drawn cyan; null: none.
  const GlassMask* glass = nullptr;
};
/// Draws the overview (map, true and estimated paths, marbles true/mapped/collected, start,
/// collisions, legend) and writes it as PNG at `png_path`. Longest side max_px.
void writeOverviewPng(const OverviewContent& content, int max_px, const std::string& png_path);

}  // namespace marblebot
