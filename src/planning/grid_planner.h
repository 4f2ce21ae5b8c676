#pragma once
// The grid planner (private to the planning library; path_planner.h is its public face):
// shortest paths on a lattice of points over the map, every point keeping the clearance, then
// pulled taut along straight segments that keep it too.
//
//  - Lattice: points every `stride` cells (at cell centres). An edge between two points keeps
//    the clearance at every point when both ends have it plus half the edge's length (the field
//    is 1-Lipschitz): a point with the clearance + half the spacing takes orthogonal edges, one
//    with + half the diagonal takes diagonal edges too. With the lattice at 0.05 m a door
//    0.65 m wide passes at 0.3 m clearance.
//  - Feasibility is decided exactly on that graph, before any search: the 4-connected
//    components of the valid points (computed once per planner, i.e. per clearance); start and
//    goal join the lattice through the valid points near them whose segment to them keeps the
//    clearance (sampled densely: an end may sit exactly at the clearance); different
//    components: no path, at no cost.
//  - Search: A* (Hart, Nilsson & Raphael 1968) with the octile distance as heuristic, ties
//    broken by point index, so a query's result depends on nothing but the map, the clearance
//    and the query (no random numbers, no clock).
//  - Shortening: string pulling: from each kept vertex the farthest later vertex whose straight
//    segment keeps the clearance (segmentClearanceBound, never optimistic). The result has no
//    loops and no reversal, and is within a few per cent of the shortest path at that
//    clearance.
//  - Preferred clearance (optional, off by default): an edge costs its length times
//    1 + weight x shortfall, the shortfall of its ends' clearance below the preferred one as a
//    share of (preferred - clearance), so the search keeps off walls where the room allows it
//    (the middle of a door, wide round a corner) and hugs them only where it must; the octile
//    heuristic stays admissible (no edge costs less than its length). String pulling then keeps,
//    on each segment, the least clearance of the lattice vertices it replaces (up to the
//    preferred one, less one cell for the bound's pessimism), so it cannot cut those corners
//    back to the bare clearance.
#include <cstdint>
#include <optional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::planning_detail {

struct GridSearchStats {
  std::uint64_t expansions = 0;  ///< A* expansions
  bool disconnected = false;     ///< decided by the components, no search
};

/// The preferred clearance (m) and its cost weight; off when clearance_m is not above the
/// planner's clearance or the weight is 0.
struct ClearancePreference {
  double clearance_m = 0.0;
  double weight = 0.0;
};

class GridPlanner {
 public:
  /// Keeps references to grid and field. stride: lattice spacing in cells (>= 1).
  GridPlanner(const OccupancyGrid& grid, const DistanceField& field, double clearance_m, int stride,
              ClearancePreference preference = {});
  /// The taut path from `from` to `to` (both must keep the clearance), or none when they are
  /// not connected at this clearance. `stats` (optional) says what it cost.
  std::optional<std::vector<Point2>> plan(Point2 from, Point2 to,
                                          GridSearchStats* stats = nullptr) const;
  /// The lattice path before shortening (for the comparison with the grid optimum).
  std::optional<std::vector<Point2>> latticePath(Point2 from, Point2 to,
                                                 GridSearchStats* stats = nullptr) const;
  /// Whether `from` and `to` join one component of the lattice (the exact feasibility test).
  bool connected(Point2 from, Point2 to) const;
  /// Whether every point of the segment a-b keeps the clearance (never optimistic).
  bool segmentClear(Point2 a, Point2 b) const;
  /// Whether a short segment joining a query's end (which may sit exactly at the clearance,
  /// where no bound can certify anything) to the lattice keeps the clearance: the exact field
  /// sampled every eighth of a cell.
  bool joinClear(Point2 end, Point2 lattice_point) const;
  /// String pulling over `path`'s vertices.
  std::vector<Point2> pullTaut(const std::vector<Point2>& path) const;

 private:
  struct Entry {  // a lattice point joined to a query's end, with the segment's length
    int point;
    double cost_m;
  };
  Point2 position(int point) const;
  std::vector<Entry> entries(Point2 p) const;
  void labelComponents();
  std::optional<std::vector<int>> search(const std::vector<Entry>& sources,
                                         const std::vector<Entry>& targets, Point2 goal,
                                         GridSearchStats* stats) const;

  /// Whether the lattice edge from point u to its neighbour (u + di, u + dj) keeps the
  /// clearance (both ends in the lattice).
  bool edgeValid(int u, int di, int dj) const;
  bool prefersClearance() const { return !shortfall_.empty(); }
  /// The clearance a shortcut must keep to replace a stretch whose least clearance is
  /// `stretch_m`: the bare clearance, or with a preference as much of the stretch's as preferred.
  double shortcutClearance(double stretch_m) const;
  bool segmentKeeps(Point2 a, Point2 b, double clearance_m) const;

  const OccupancyGrid& grid_;
  const DistanceField& field_;
  double clearance_m_;
  int stride_;
  int cols_ = 0, rows_ = 0;              ///< lattice size
  double spacing_m_ = 0.0;               ///< between lattice points
  std::vector<std::uint8_t> level_;      ///< 0: none, 1: orthogonal edges, 2: diagonal too
  std::vector<std::int32_t> component_;  ///< -1 for points with no edge
  ClearancePreference preference_;
  std::vector<float> shortfall_;  ///< per point, in [0, 1]; empty without a preference
  // Search workspace, reused across queries (a query's entries carry its stamp).
  mutable std::vector<double> g_;
  mutable std::vector<std::int32_t> parent_;
  mutable std::vector<std::uint32_t> seen_, closed_;  ///< query number when set
  mutable std::uint32_t query_ = 0;
};

}  // namespace marblebot::planning_detail
