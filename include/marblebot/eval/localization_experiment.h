#pragma once
// `marblebot eval localization`: the seed's journal A3 redone over seeds (issue #5). An
// episode drives the robot with the reactive wander; the particle filter and raw odometry
// estimate its pose; ground truth scores them. Cases:
//   tracking   from the known start (the seed's case), `minutes` of sim time per seed;
//   global     from a uniform start over free space, `global_seconds` per seed;
//   kidnapped  tracking, then the robot is teleported at kidnap_at_s, kidnap_seconds more;
//   soak       one long run (`minutes`, e.g. 1440 for 24 h) with resident memory sampled.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/metrics.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/episode.h"

namespace marblebot::eval {

struct LocalizationExperimentOptions {
  std::vector<std::string> cases{"tracking", "global", "kidnapped"};
  int runs = 10;                  ///< seeds per case (soak: always 1)
  std::uint64_t first_seed = 1;   ///< runs use first_seed .. first_seed + runs - 1
  double minutes = 10.0;          ///< sim minutes per tracking / soak run
  double global_seconds = 60.0;   ///< sim seconds per global run
  double kidnap_at_s = 120.0;     ///< sim second of the kidnapping
  double kidnap_seconds = 120.0;  ///< sim seconds after it
  ConvergenceBound converged;     ///< issue #5's acceptance bounds
  /// Set by Ctrl-C: the run in progress stops at the next tick and is kept as it is (its sim_s
  /// says how far it got); no further run starts.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Throws InputError naming the option when out of range.
  void validate() const;
};

struct LocalizationRun {
  std::string case_name;
  std::uint64_t seed = 0;
  double sim_s = 0.0;
  double pf_rmse_m = 0.0, pf_p95_m = 0.0, pf_max_m = 0.0, pf_heading_rmse_deg = 0.0;
  double odom_rmse_m = 0.0, odom_final_m = 0.0;
  double converged_s = -1.0;  ///< global: time to converge; kidnapped: time to recover; -1 never
  double rss_start_mb = 0.0, rss_end_mb = 0.0;
  std::vector<double> rss_hourly_mb;  ///< resident memory at each full sim hour
  LocalizationSummary filter;
  std::vector<ErrorSample> series;  ///< 1 Hz
};

/// Sim seconds of a case: global_seconds, kidnap_at_s + kidnap_seconds, else minutes.
double localizationCaseDuration(const std::string& case_name,
                                const LocalizationExperimentOptions& options);

/// The true start of a case: the map's start (else the most open place); for "global" a random
/// free place drawn from the seed (stream "global-start").
Pose2 localizationCaseStart(const std::string& case_name, std::uint64_t seed, const LoadedMap& map,
                            const DistanceField& field, double robot_radius_m);

/// One localization case as an observer of an episode driven by the reactive wander with the
/// particle filter (what `marblebot run --route none --localization pf --localization-case`
/// adds): samples the filter's and odometry's errors against the truth (10 Hz; 1 Hz in the
/// soak, whose 24 h at 10 Hz held 35 MB of samples), kidnaps the robot once in the kidnapped
/// case, and reads resident memory every sim hour.
class LocalizationCaseObserver final : public TickObserver {
 public:
  LocalizationCaseObserver(const std::string& case_name, std::uint64_t seed,
                           const OccupancyGrid& grid, const DistanceField& field,
                           const LocalizationExperimentOptions& options, double dt_s);
  /// Sim seconds between error samples.
  static double sampleInterval(const std::string& case_name);
  std::string name() const override { return "localization_errors"; }
  void onStart(Episode& episode) override;
  void onTick(Episode& episode, const TickRecord& tick) override;
  /// After the run: its figures, scored (statistics, convergence or recovery time).
  LocalizationRun finish(const Episode& episode) const;

 private:
  LocalizationRun run_;
  std::vector<ErrorSample> samples_;
  const OccupancyGrid& grid_;
  const DistanceField& field_;
  LocalizationExperimentOptions options_;
  double kidnap_at_s_;
  RandomStream kidnap_random_;
  bool kidnapped_ = false;
  std::uint64_t sample_every_, hour_every_;
};

/// localization.json of a case run: every field of the run, the 1 Hz series included, with
/// exact doubles; resident memory and the filter's wall time per update under "profile"
/// (they vary between identical runs).
std::string localizationRunJson(const LocalizationRun& run);
/// Reads localizationRunJson's text back; throws InputError naming `source` when malformed.
LocalizationRun parseLocalizationRunJson(const std::string& text, const std::string& source);

/// One case and seed on `map` (its start pose, else the most open place). Throws RunError when the
/// map has no place to kidnap to.
LocalizationRun runLocalizationCase(const std::string& case_name, std::uint64_t seed,
                                    const Config& config, const LoadedMap& map,
                                    const DistanceField& field,
                                    const LocalizationExperimentOptions& options);

/// Every case and seed, in order; `progress` is called after each run.
std::vector<LocalizationRun> runLocalizationExperiment(
    const Config& config, const LoadedMap& map, const DistanceField& field,
    const LocalizationExperimentOptions& options,
    const std::function<void(const LocalizationRun&)>& progress = {});

/// localization_runs.csv, localization_error.csv (1 Hz), and one summary paragraph per case.
std::string localizationRunsCsv(const std::vector<LocalizationRun>& runs);
std::string localizationErrorCsv(const std::vector<LocalizationRun>& runs);
std::string localizationCaseSummary(const std::string& case_name,
                                    const std::vector<LocalizationRun>& runs,
                                    const LocalizationExperimentOptions& options);
/// The files of the experiment, in the order they are written.
std::vector<std::string> localizationOutputFiles(const LocalizationExperimentOptions& options);
/// Writes every file of the experiment into `out`; returns the summary text.
std::string writeLocalizationOutputs(const std::vector<LocalizationRun>& runs,
                                     const LocalizationExperimentOptions& options,
                                     const OutputDirectory& out);

}  // namespace marblebot::eval
