#pragma once
// Passages the world has closed though the map shows them open (issue #19: a closed door, a box
// or moved furniture across the way), found with the robot's own lidar and kept in the mission's
// planning map (private to the mission library).
//
// On each scan while a leg is followed, the returns the map does not explain are gathered: their
// endpoint lies farther than min_map_distance_m from every wall of the planning map (the
// blockages marked so far included), and returns near the mapped marbles still to fetch are left
// out (they are targets). Those in the corridor the robot sweeps along the next look_ahead_m of
// its path block the way when they are at least min_returns, span at least min_width_m, and are
// not a marble: within marble_rms_m (root mean square) of a circle of the marble's radius (+-
// marble_radius_tolerance_m; the algebraic circle fit of Kasa, "A circle fitting procedure and
// its error analysis", IEEE Trans. Instrum. Meas. 1976). A marble the camera has not mapped yet
// is collected by touching it, not avoided.
// A blockage seen on every scan for persist_s, its returns' centre moving less than
// kSameBlockageM between scans and drifting less than kMaxDriftM over the persistence (a person
// walking across is not a blockage, one who stands is), is confirmed. Its returns on that scan
// (those in the corridor, and when they lie on a straight line, those on it up to 1 m beyond: the
// rest of a door's leaf or a box's face), in cells that unexplained returns hit on at least
// kMinHitShare of the scans since it was first seen (a spurious return or a mixed pixel seldom hits
// one cell twice, and in a narrow corridor one wrong cell would close it), are then marked occupied
// in the planning map, and so is the line between neighbouring such returns closer than the robot's
// width. The planning map's distance field is then rebuilt. The mission replans on that map;
// what only the passage led to is skipped with the reason. Marks stay for the rest of the
// mission, unless seen through: when the beams through the centre of a blockage's marked cells
// end beyond it (a person who stood in the way and walked on), it is taken back.
#include <optional>
#include <utility>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::mission_detail {

struct BlockedPassageOptions {
  double corridor_half_width_m = 0.35;  ///< the swept corridor: robot radius + a margin (m)
  double look_ahead_m = 3.0;            ///< along the path from the robot (m)
  double min_map_distance_m = 0.1;      ///< farther than this from a mapped wall: unexplained (m)
  double min_width_m = 0.1;             ///< the returns in the corridor span at least this (m)
  double marble_radius_m = 0.5;         ///< returns this close to a circle ...
  double marble_rms_m = 0.02;           ///< ... of the marble's radius ...
  double marble_radius_tolerance_m = 0.15;  ///< ... +- this: a marble, not a blockage (m)
  int min_returns = 3;
  double persist_s = 1.0;      ///< seen on every scan this long: confirmed (sim s)
  double mask_radius_m = 0.7;  ///< returns this close to a pending marble are left out (m)
};

/// A blockage confirmed and marked: the extreme returns of it across the corridor (world m).
struct BlockedPassage {
  double t_s = 0.0;
  Point2 a;
  Point2 b;
  int returns = 0;  ///< in the corridor when confirmed
  int cells_marked = 0;
  Point2 middle() const { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }
  double width() const { return distance(a, b); }
};

/// Points every step_m along `path` (world m) from arc length from_m to from_m + length_m, and
/// the path's end when it lies in that stretch.
std::vector<Point2> pathSamplesAhead(const std::vector<Point2>& path, double from_m,
                                     double length_m, double step_m);

/// The least-squares circle through `points` (Kasa's algebraic fit) and the root mean square of
/// the points' distances to it. Empty for fewer than 3 points or points on a line.
struct CircleFit {
  Point2 centre;
  double radius_m = 0.0;
  double rms_m = 0.0;
};
std::optional<CircleFit> fitCircle(const std::vector<Point2>& points);

/// The two points of `points` farthest apart (the first twice for a single point).
std::pair<Point2, Point2> farthestPair(const std::vector<Point2>& points);

class BlockedPassages {
 public:
  /// A return the map does not explain: its endpoint and whether it is in the corridor ahead.
  struct Return {
    Point2 at;
    bool ahead = false;
  };

  /// Copies the map and its field: the planning map starts as the map.
  BlockedPassages(const OccupancyGrid& map, const DistanceField& map_field,
                  const BlockedPassageOptions& options);

  /// One scan from a robot at `robot` (world pose estimate), following a path whose next part is
  /// `path_ahead` (samples, world m); `pending` are the mapped marbles still to fetch. Returns
  /// the blockage confirmed on this scan, if one was; the planning map then holds it.
  /// Call clearSeenThrough first.
  std::optional<BlockedPassage> observe(double t_s, const LaserScan& scan, const Pose2& robot,
                                        const std::vector<Point2>& path_ahead,
                                        const std::vector<Point2>& pending);
  /// Marks `cells` (those free in the planning map) as one blockage from a to b, found otherwise
  /// than along the path (mission.watch_doorways: a doorway seen closed). nullopt when none of
  /// the cells was free, or a blockage here was undone before (undoLast).
  std::optional<BlockedPassage> markCells(double t_s, const std::vector<CellIndex>& cells, Point2 a,
                                          Point2 b);
  /// Takes back the blockages the scan sees through (see the top of this file); returns them
  /// (the planning map changed when any).
  std::vector<BlockedPassage> clearSeenThrough(const LaserScan& scan, const Pose2& robot);
  /// A leg was started: what was seen along the last one starts over.
  void resetCandidate() { candidate_.reset(); }
  /// Takes the last blockage back (the mission found that it would cut the robot off from where
  /// it has been: the marks, not the world, are wrong) and never confirms one there again.
  void undoLast();
  /// What looked like a marble at `at` (world m) is not one (mission.reject_unround_marbles):
  /// returns near it are no longer spared as a marble's (a red cylinder of about the marble's
  /// radius fits its circle; spared, it was never marked and the robot pushed against it).
  void notAMarble(Point2 at) { not_marbles_.push_back(at); }
  /// Takes back every blockage marked (they are found again where they still are).
  void forgetAll();
  /// Takes back every blockage but the last one marked; returns how many.
  int forgetAllButLast();

  /// The map with the blockages marked, and its distance field (stable objects: planners may
  /// keep references; they change only when observe() returns a blockage or clearSeenThrough
  /// one).
  const OccupancyGrid& grid() const { return grid_; }
  const DistanceField& field() const { return field_; }
  /// Blockages marked and not taken back.
  const std::vector<BlockedPassage>& passages() const { return passages_; }
  /// Every blockage ever marked, taken back or not (for the report).
  const std::vector<BlockedPassage>& history() const { return history_; }

 private:
  struct Candidate {
    double since_s = 0.0;
    Point2 first_centre;  ///< of the returns on the candidate's first scan
    Point2 centre;
    int scans = 0;
    std::vector<std::pair<std::size_t, int>> hits;  ///< (cell index, scans it was hit on)
  };

  std::vector<Return> unexplainedReturns(const LaserScan& scan, const Pose2& robot,
                                         const std::vector<Point2>& path_ahead,
                                         const std::vector<Point2>& pending) const;
  bool blocksTheWay(const std::vector<Point2>& ahead) const;
  bool seenThrough(std::size_t passage, const LaserScan& scan, const Pose2& scanner) const;
  /// A blockage whose cells were just marked (its marked_ entry pushed): the field rebuilt and
  /// it recorded; returns it.
  BlockedPassage recordMarked(const BlockedPassage& passage);
  void unmark(std::size_t passage);
  void countHits(const std::vector<Return>& returns);
  bool hitOften(Point2 p) const;
  int markAround(const std::vector<Return>& returns, const std::vector<Point2>& ahead);
  std::size_t cellIndex(CellIndex c) const {
    return static_cast<std::size_t>(c.row) * grid_.cols() + c.col;
  }

  OccupancyGrid grid_;
  DistanceField field_;  ///< of grid_: a return near a marked blockage is explained too
  BlockedPassageOptions options_;
  std::optional<Candidate> candidate_;
  std::vector<BlockedPassage> passages_;
  std::vector<std::vector<CellIndex>> marked_;  ///< per passage, the cells it marked
  std::vector<Point2> rejected_;                ///< centres of the blockages undone
  std::vector<Point2> not_marbles_;             ///< see notAMarble
  std::vector<BlockedPassage> history_;
};

}  // namespace marblebot::mission_detail
