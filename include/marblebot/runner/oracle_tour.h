#pragma once
// The mission's efficiency against an oracle that knows where the marbles are (issue #18, item
// 1): the shortest open tour from the start through every marble, on geodesics at the robot's
// clearance (the route's own distances, rooms/route.h), and what the run did against it.
// Evaluation only: computed from ground truth after the run, never seen by the robot stack.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/run_report.h"

namespace marblebot {

struct OracleTour {
  double length_m = 0.0;  ///< through every reachable marble
  int marbles = 0;        ///< reachable ones in the tour
  int unreachable = 0;    ///< no place within touching distance where the robot fits
};

/// A marble is collected by touching it: the robot's centre within `touch_m` (robot radius +
/// marble radius) of it, at `clearance_m` from the walls. The order is chosen on the places
/// nearest to the marbles (exact by Held-Karp up to 13 marbles, else the best-known tour of an
/// iterated local search from `seed`'s "oracle" stream, rooms/route.h); then each visit moves
/// to the touching place that shortens its straight legs most, and the tour is measured on
/// geodesics. An approximation of the shortest tour (TSP with neighbourhoods): an upper bound.
OracleTour oracleTour(const OccupancyGrid& grid, const DistanceField& field, Point2 start,
                      const std::vector<Point2>& marbles, double clearance_m, double touch_m,
                      double geodesic_cell_m, std::uint64_t seed);

/// summary.json's "efficiency": the oracle's tour and time (at control.max_speed_m_s), the
/// run's distance and sim time over them, the SPL-like score success x oracle length /
/// max(driven, oracle length) (success: every marble collected), and the sim times of the
/// first, median and last marble collected (null when none).
std::vector<std::pair<std::string, double>> efficiencyFigures(
    const OracleTour& oracle, double oracle_speed_m_s, double driven_m, double sim_time_s,
    const std::vector<MarbleRecord>& marbles);

}  // namespace marblebot
