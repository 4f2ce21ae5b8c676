#pragma once
// Metrics of the experiments (evaluation side: computed from ground truth). Each is a plain
// function or a small accumulator, unit-tested against hand computations (tests/eval).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/map/raster.h"

namespace marblebot::eval {

/// Root mean square of `values`; 0 when there are none.
double rms(const std::vector<double>& values);
/// Arithmetic mean; 0 when there are none.
double mean(const std::vector<double>& values);
/// Nearest-rank percentile: the ceil(fraction * n)-th smallest value (the smallest for
/// fraction 0); 0 when there are none. fraction in [0, 1].
double percentile(std::vector<double> values, double fraction);
/// The k-th smallest value (0-based) of `values`, which must hold more than k values.
float nthSmallest(std::vector<float> values, std::size_t k);

/// A localization error sample: the filter and odometry against the truth.
struct ErrorSample {
  double t_s = 0.0;
  double pf_m = 0.0;                ///< position error of the estimate (m)
  double pf_heading_deg = 0.0;      ///< |heading error| (deg)
  double odom_m = 0.0;              ///< position error of raw odometry (m)
  double pf_inlier_fraction = 0.0;  ///< the filter's fit measure at its last update
};

/// When an estimate counts as converged: within position_m (and heading_deg when asked) for
/// hold_s in a row (issue #5's bounds).
struct ConvergenceBound {
  double position_m = 0.25;
  double heading_deg = 10.0;
  double hold_s = 10.0;
};
/// First sample time >= from_s at which the error is within `bound` and stays so for
/// bound.hold_s (or to the end of the series), minus from_s; -1 if never.
double convergenceTime(const std::vector<ErrorSample>& samples, double from_s, bool check_heading,
                       const ConvergenceBound& bound = {});

/// Share of the reachable free area (the largest region of FreeRegions) passed within
/// radius_m of the points given: cells whose centre offset from the point's cell is within
/// the radius count.
class CoverageCounter {
 public:
  /// Keeps references to `grid` and `regions` (findFreeRegions for the robot's radius).
  CoverageCounter(const OccupancyGrid& grid, const FreeRegions& regions, double radius_m);
  /// Marks the reachable cells near `p` (world m); returns how many were new.
  int cover(Point2 p);
  long coveredCells() const { return covered_count_; }
  long reachableCells() const { return reachable_; }
  double share() const;

 private:
  const OccupancyGrid& grid_;
  const FreeRegions& regions_;
  double radius_m_;
  std::vector<std::uint8_t> covered_;
  long reachable_ = 0, covered_count_ = 0;
};

/// Share of time stuck: of the position samples that have a full window before them, those
/// that moved less than distance_m over the last `window` samples (issue #4: 0.2 m in 10 s).
class StuckCounter {
 public:
  StuckCounter(std::size_t window, double distance_m) : window_(window), distance_m_(distance_m) {}
  void add(Point2 p);
  std::uint64_t judged() const { return judged_; }
  std::uint64_t stuck() const { return stuck_; }
  double share() const { return judged_ ? double(stuck_) / judged_ : 0.0; }

 private:
  std::size_t window_;
  double distance_m_;
  std::deque<Point2> recent_;
  std::uint64_t judged_ = 0, stuck_ = 0;
};

}  // namespace marblebot::eval
