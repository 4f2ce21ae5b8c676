#pragma once
// A recorded log through the particle filter (issue #19, item 3): each record's odometry, then
// its scan, as a run feeds the filter every tick and every scan. Robot stack only: the log's
// reference poses (TRUEPOS) are passed through for evaluation, never shown to the filter.
#include <cstdint>
#include <optional>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot {

struct LogReplayStep {
  double t_s = 0.0;  ///< the scan's timestamp
  Pose2 estimate;    ///< map frame, after the scan
  Pose2 odometry;    ///< odometry frame, as logged
  LocalizerStatus status = LocalizerStatus::kNotInitialised;
};

struct LogReplay {
  std::vector<LogReplayStep> steps;  ///< one per record
  LocalizationSummary summary;
};

/// Replays `records` through a MonteCarloLocalizer of `grid` with `options` and `seed` (a run
/// uses deriveSeed(sim.seed, "localization"), so the same seed gives the same draws). `start`:
/// initialised there with options' initial spread, as a run is; nullopt: global localization.
LogReplay replayLog(const OccupancyGrid& grid, const LocalizationConfig& options,
                    const std::vector<CarmenScanRecord>& records, const std::optional<Pose2>& start,
                    std::uint64_t seed);

}  // namespace marblebot
