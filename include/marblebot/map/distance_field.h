#pragma once
// Clearance: the Euclidean distance (m) from a point to the nearest wall surface, where a wall
// is every cell that is not free (its whole square, as the simulator's boxes fill it) and the
// area outside the grid. A free cell next to a wall therefore reads half a cell at its centre,
// not a whole one (issue #14: the centre-to-centre transform was half a cell optimistic).
//
// Exact by construction, at cell centres and at any point:
//  - Cell centres: the separable exact transform of Felzenszwalb & Huttenlocher ("Distance
//    transforms of sampled functions", Theory of Computing 2012) with the distance to a square
//    instead of to a point. Per row, the gap to the nearest wall square is max(0, |dx| - 1/2)
//    cells; per column the squared total is the lower envelope of parabolas with vertices half
//    a cell either side of each row (the vertical gap is |dy| - 1/2 beyond the row itself), so
//    the result is the exact distance to the union of squares, and each cell keeps the square
//    it is nearest to (its feature).
//  - Any point: the least distance to the features of the 6 x 6 cell centres around it and
//    to the wall squares adjacent to its cell. A point's nearest square is the feature of a
//    centre near it except where ties between equally near squares hide one of them; the 6 x 6
//    block holds a centre on the far side of every such tie. tests/map/distance_field_test
//    checks it against the brute-force distance to every wall square on random maps.
// Used for every clearance check: start poses, marble spawning, rooms and nodes, paths, the
// likelihood field. Copies share the (immutable) tables.
#include <cstdint>
#include <memory>
#include <vector>

#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const OccupancyGrid& grid);

  int cols() const { return data_ ? data_->cols : 0; }
  int rows() const { return data_ ? data_->rows : 0; }
  /// Distance (m) from a cell's centre to the nearest wall surface; 0 for non-free cells and
  /// outside the grid.
  double at(CellIndex c) const;
  /// Distance (m) from a world point to the nearest wall surface; 0 inside non-free cells and
  /// outside the grid.
  double atWorld(Point2 p) const;
  /// Largest at() over the grid (m); 0 when no cell is free.
  double maxDistance() const { return data_ ? data_->max_distance_m : 0.0; }

 private:
  struct Data {
    int cols = 0;
    int rows = 0;
    double resolution_m = 0.05;
    Point2 origin{};
    std::vector<float> distance_m;      ///< row-major, at cell centres
    std::vector<std::int32_t> feature;  ///< row-major: the nearest wall square, packed
    double max_distance_m = 0.0;
  };
  std::shared_ptr<const Data> data_;
};

}  // namespace marblebot
