#pragma once
// `marblebot report DIR` (issue #15): the tables and plots of any folder of runs (a local or a
// Slurm sweep, an eval's runs, or loose `marblebot run` folders found recursively), per map
// and variant over seeds: mean, standard deviation and the 95% Student t interval of every
// metric, and the paired difference of each variant from a baseline over the (map, seed)
// pairs both made. Everything is sorted and no wall-clock figure enters, so the same runs give
// the same report byte for byte, wherever and in whatever order they were made.
//
// Runs of a sweep take their map, variant and seed from its manifest.json; a loose run takes
// the map's file stem and the seed from its summary.json, and as its variant the options of
// its command other than the map and seed ("default" when there are none). A run of a
// manifest is "ok" when it is finished (runFinished), "failed" when its status says so (its
// error is reported), "interrupted" when it stopped early, else "missing".
//
// Metrics: of a mission, from summary.json: mission_complete (1 when the mission ended with
// mission_complete), collected_share and mapped_0_3m_share (of the marbles), marble_error_m;
// of every run collisions, distance_m, sim_time_s, localization_rmse_m; of a localization case,
// from its localization.json: pf_rmse_m, pf_p95_m, pf_heading_rmse_deg, odom_final_m, converged
// (global, kidnapped: 1 when converged or recovered), converged_s (when it did).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

struct ReportRun {
  std::string id;  ///< the manifest's id, else the folder relative to the report's root
  std::string map, variant;
  std::uint64_t seed = 0;
  std::string status;  ///< ok | failed | interrupted | missing
  int exit_code = 0;
  std::string error;
  std::string dir;                                      ///< the run's folder
  std::vector<std::pair<std::string, double>> metrics;  ///< in a fixed order; NaN: none
};

struct ReportRuns {
  std::vector<ReportRun> runs;        ///< sorted by map, variant, seed, id
  std::vector<std::string> variants;  ///< the first manifest's order, then the rest sorted
};

/// Every run under `root` (recursively; `skip` and everything under it is left out).
ReportRuns collectReportRuns(const std::string& root, const std::string& skip = "");

/// The metrics of one finished run folder.
std::vector<std::pair<std::string, double>> runMetrics(const std::string& dir);

/// The report's files: report.md, report_runs.csv, report_summary.csv, report_paired.csv,
/// report_<metric>.png. `baseline`: the variant the others are paired with ("" : the first
/// of runs.variants).
std::vector<std::string> writeSweepReport(const ReportRuns& runs, const std::string& baseline,
                                          const OutputDirectory& out);

}  // namespace marblebot::eval
