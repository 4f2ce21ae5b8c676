#include "marblebot/localization/log_replay.h"

namespace marblebot {

LogReplay replayLog(const OccupancyGrid& grid, const LocalizationConfig& options,
                    const std::vector<CarmenScanRecord>& records, const std::optional<Pose2>& start,
                    std::uint64_t seed) {
  MonteCarloLocalizer filter(grid, options, seed);
  if (start) {
    const double s = options.initial_stddev_m;
    filter.initialiseAt(*start, diagonalCovariance(s, s, degToRad(options.initial_stddev_deg)));
  } else {
    filter.initialiseGlobal();
  }
  LogReplay replay;
  replay.steps.reserve(records.size());
  for (const CarmenScanRecord& r : records) {
    filter.addOdometry(r.odometry);
    filter.addScan(r.scan);
    replay.steps.push_back({r.scan.stamp_s, filter.estimate(), r.odometry.pose, filter.status()});
  }
  replay.summary = filter.summary();
  return replay;
}

}  // namespace marblebot
