#include "marblebot/eval/localization_experiment.h"

#include "marblebot/eval/interruption.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/report/charts.h"
#include "marblebot/runner/episode.h"
#include "marblebot/runner/run.h"

namespace marblebot::eval {
namespace {

double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return static_cast<double>(pages_resident) * 4096.0 / (1024.0 * 1024.0);
}

// Random places need this much clearance (m): kidnapping targets and global starts.
constexpr double kRandomPlaceClearanceM = 0.7;
// Kidnapping targets are at least this far (m) from where the robot was.
constexpr double kKidnapDistanceM = 10.0;

// A random pose with room for the robot, at least `min_distance_m` from `away_from`.
Pose2 randomPlace(const OccupancyGrid& grid, const DistanceField& field, const Pose2& away_from,
                  double min_distance_m, RandomStream& random) {
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const CellIndex c{static_cast<int>(random.uniformIndex(grid.cols())),
                      static_cast<int>(random.uniformIndex(grid.rows()))};
    if (!grid.isFree(c) || field.at(c) < kRandomPlaceClearanceM) continue;
    const Point2 p = grid.cellCentre(c);
    if (std::hypot(p.x - away_from.x, p.y - away_from.y) < min_distance_m) continue;
    return {p.x, p.y, random.uniform(-kPi, kPi)};
  }
  throw RunError("eval localization: no free place to teleport the robot to");
}

int runsOfCase(const std::string& case_name, const LocalizationExperimentOptions& o) {
  return case_name == "soak" ? 1 : o.runs;
}

// Statistics: tracking and soak over the whole run; global after convergence; kidnapped
// before the kidnapping (the recovery time is its own figure).
void scoreRun(LocalizationRun& r, const std::vector<ErrorSample>& samples,
              const LocalizationExperimentOptions& o) {
  if (r.case_name == "global") r.converged_s = convergenceTime(samples, 0.0, true, o.converged);
  if (r.case_name == "kidnapped")
    r.converged_s = convergenceTime(samples, o.kidnap_at_s, false, o.converged);
  std::vector<double> pf, heading, odom;
  for (const ErrorSample& e : samples) {
    if (r.case_name == "global" && (r.converged_s < 0.0 || e.t_s < r.converged_s)) continue;
    if (r.case_name == "kidnapped" && e.t_s >= o.kidnap_at_s) continue;
    pf.push_back(e.pf_m);
    heading.push_back(e.pf_heading_deg);
    odom.push_back(e.odom_m);
  }
  r.pf_rmse_m = rms(pf);
  r.pf_p95_m = percentile(pf, 0.95);
  r.pf_max_m = pf.empty() ? 0.0 : *std::max_element(pf.begin(), pf.end());
  r.pf_heading_rmse_deg = rms(heading);
  r.odom_rmse_m = rms(odom);
  r.odom_final_m = samples.empty() ? 0.0 : samples.back().odom_m;
  const auto per_second = static_cast<std::size_t>(
      std::lround(1.0 / LocalizationCaseObserver::sampleInterval(r.case_name)));
  for (std::size_t i = 0; i < samples.size(); i += per_second) r.series.push_back(samples[i]);
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

}  // namespace

double localizationCaseDuration(const std::string& case_name,
                                const LocalizationExperimentOptions& o) {
  if (case_name == "global") return o.global_seconds;
  if (case_name == "kidnapped") return o.kidnap_at_s + o.kidnap_seconds;
  return o.minutes * 60.0;
}

void LocalizationExperimentOptions::validate() const {
  if (runs < 1 || runs > 10000) throw InputError("--runs: expected an integer in [1, 10000]");
  if (!(minutes > 0.0 && minutes <= 1e5)) throw InputError("--minutes: expected (0, 1e5]");
  for (const std::string& c : cases)
    if (c != "tracking" && c != "global" && c != "kidnapped" && c != "soak")
      throw InputError("--cases " + c + ": expected tracking, global, kidnapped or soak");
}

LocalizationCaseObserver::LocalizationCaseObserver(const std::string& case_name, std::uint64_t seed,
                                                   const OccupancyGrid& grid,
                                                   const DistanceField& field,
                                                   const LocalizationExperimentOptions& options,
                                                   double dt_s)
    : grid_(grid),
      field_(field),
      options_(options),
      kidnap_at_s_(case_name == "kidnapped" ? options.kidnap_at_s : -1.0),
      kidnap_random_(seed, "kidnap"),
      sample_every_(std::max<std::uint64_t>(1, ticksIn(sampleInterval(case_name), dt_s))),
      hour_every_(std::max<std::uint64_t>(1, ticksIn(3600.0, dt_s))) {
  run_.case_name = case_name;
  run_.seed = seed;
}

double LocalizationCaseObserver::sampleInterval(const std::string& case_name) {
  return case_name == "soak" ? 1.0 : 0.1;
}

void LocalizationCaseObserver::onStart(Episode& /*episode*/) {
  run_.rss_start_mb = residentMegabytes();
}

void LocalizationCaseObserver::onTick(Episode& episode, const TickRecord& tick) {
  if (kidnap_at_s_ >= 0.0 && !kidnapped_ && tick.t_s >= kidnap_at_s_) {
    const Pose2 here = episode.simulator().truePose();
    episode.teleportRobot(randomPlace(grid_, field_, here, kKidnapDistanceM, kidnap_random_));
    kidnapped_ = true;
  }
  if (tick.tick % hour_every_ == 0) run_.rss_hourly_mb.push_back(residentMegabytes());
  if (tick.tick % sample_every_ != 0) return;
  const Pose2 truth = episode.simulator().truePose();
  const MonteCarloLocalizer& filter = *episode.filter();
  const Pose2 estimate = filter.estimate();
  samples_.push_back({tick.t_s, distance(truth, estimate),
                      std::abs(radToDeg(angleDifference(estimate.theta, truth.theta))),
                      distance(truth, tick.odometry_world),
                      filter.lastEstimate().beam_inlier_fraction});
}

LocalizationRun LocalizationCaseObserver::finish(const Episode& episode) const {
  LocalizationRun result = run_;
  result.sim_s = episode.simulator().time();
  result.rss_end_mb = residentMegabytes();
  result.filter = episode.filter()->summary();
  scoreRun(result, samples_, options_);
  return result;
}

Pose2 localizationCaseStart(const std::string& case_name, std::uint64_t seed, const LoadedMap& map,
                            const DistanceField& field, double robot_radius_m) {
  // Tracking, kidnapped and soak start at the map's start; the global case starts at a random
  // place per seed (bigworld's start is the mouth of a 70 m corridor that looks, for a minute
  // of driving, like the perpendicular one: see the closing note of issue #5).
  const Pose2 start = chooseStartPose(std::nullopt, map, field, robot_radius_m);
  if (case_name != "global") return start;
  RandomStream start_random(seed, "global-start");
  return randomPlace(map.grid, field, start, 0.0, start_random);
}

LocalizationRun runLocalizationCase(const std::string& case_name, std::uint64_t seed,
                                    const Config& base, const LoadedMap& map,
                                    const DistanceField& field,
                                    const LocalizationExperimentOptions& o) {
  EpisodeSpec spec;
  spec.grid = &map.grid;
  spec.glass = &map.glass;
  spec.config = base;
  spec.config.sim.seed = seed;
  spec.localization = LocalizationMode::kParticleFilter;
  spec.start = localizationCaseStart(case_name, seed, map, field, base.robot.radius_m);
  spec.global_localization = case_name == "global";
  spec.max_ticks = ticksIn(localizationCaseDuration(case_name, o), base.sim.dt_s);
  Episode episode(spec, std::make_unique<ReactiveWanderBehaviour>(base.wander, base.robot,
                                                                  RandomStream(seed, "behaviour")));
  LocalizationCaseObserver observer(case_name, seed, map.grid, field, o, base.sim.dt_s);
  episode.addObserver(observer);
  episode.run(o.stop_requested);
  return observer.finish(episode);
}

std::vector<LocalizationRun> runLocalizationExperiment(
    const Config& config, const LoadedMap& map, const DistanceField& field,
    const LocalizationExperimentOptions& options,
    const std::function<void(const LocalizationRun&)>& progress) {
  std::vector<LocalizationRun> runs;
  for (const std::string& c : options.cases) {
    for (int i = 0; i < runsOfCase(c, options); ++i) {
      runs.push_back(runLocalizationCase(c, options.first_seed + i, config, map, field, options));
      if (progress) progress(runs.back());
      if (stopRequested(options.stop_requested)) return runs;
    }
  }
  return runs;
}

std::string localizationRunsCsv(const std::vector<LocalizationRun>& results) {
  std::ostringstream out;
  out << "case,seed,sim_s,pf_rmse_m,pf_p95_m,pf_max_m,pf_heading_rmse_deg,odom_rmse_m,"
         "odom_final_m,converged_s,updates,resamples,recoveries,injected,relocalizations,collapses,"
         "particles_min,particles_mean,particles_max,update_mean_us_wall,rss_start_mb,"
         "rss_end_mb\n";
  for (const LocalizationRun& r : results) {
    out << r.case_name << ',' << r.seed << ',' << fixed(r.sim_s, 1) << ',' << fixed(r.pf_rmse_m, 4)
        << ',' << fixed(r.pf_p95_m, 4) << ',' << fixed(r.pf_max_m, 4) << ','
        << fixed(r.pf_heading_rmse_deg, 3) << ',' << fixed(r.odom_rmse_m, 3) << ','
        << fixed(r.odom_final_m, 3) << ',' << fixed(r.converged_s, 1) << ',' << r.filter.updates
        << ',' << r.filter.resamples << ',' << r.filter.recoveries << ','
        << r.filter.injected_particles << ',' << r.filter.relocalizations << ','
        << r.filter.weight_collapses << ',' << r.filter.particles_min << ','
        << fixed(r.filter.particles_mean, 1) << ',' << r.filter.particles_max << ','
        << fixed(r.filter.update_time_mean_s * 1e6, 1) << ',' << fixed(r.rss_start_mb, 1) << ','
        << fixed(r.rss_end_mb, 1) << '\n';
  }
  return out.str();
}

std::string localizationErrorCsv(const std::vector<LocalizationRun>& results) {
  std::ostringstream out;
  out << "case,seed,t_s,pf_error_m,pf_heading_error_deg,odom_error_m,pf_inlier_fraction\n";
  for (const LocalizationRun& r : results)
    for (const ErrorSample& e : r.series)
      out << r.case_name << ',' << r.seed << ',' << fixed(e.t_s, 1) << ',' << fixed(e.pf_m, 4)
          << ',' << fixed(e.pf_heading_deg, 3) << ',' << fixed(e.odom_m, 3) << ','
          << fixed(e.pf_inlier_fraction, 3) << '\n';
  return out.str();
}

namespace {

template <class Field>
double meanOf(const std::vector<LocalizationRun>& runs, Field field) {
  double sum = 0.0;
  for (const LocalizationRun& r : runs) sum += field(r);
  return runs.empty() ? 0.0 : sum / runs.size();
}

template <class Field>
double worstOf(const std::vector<LocalizationRun>& runs, Field field) {
  double w = 0.0;
  for (const LocalizationRun& r : runs) w = std::max(w, field(r));
  return w;
}

void trackingLines(std::ostream& out, const std::vector<LocalizationRun>& runs) {
  auto mean = [&](auto f) { return meanOf(runs, f); };
  auto worst = [&](auto f) { return worstOf(runs, f); };
  out << "  pf position RMSE mean " << fixed(mean([](auto& r) { return r.pf_rmse_m; }), 4)
      << " m, worst " << fixed(worst([](auto& r) { return r.pf_rmse_m; }), 4) << " m; p95 mean "
      << fixed(mean([](auto& r) { return r.pf_p95_m; }), 4) << " m, worst "
      << fixed(worst([](auto& r) { return r.pf_p95_m; }), 4) << " m; heading RMSE mean "
      << fixed(mean([](auto& r) { return r.pf_heading_rmse_deg; }), 3) << " deg, worst "
      << fixed(worst([](auto& r) { return r.pf_heading_rmse_deg; }), 3) << " deg\n";
  out << "  odometry alone: RMSE mean " << fixed(mean([](auto& r) { return r.odom_rmse_m; }), 3)
      << " m, final drift mean " << fixed(mean([](auto& r) { return r.odom_final_m; }), 3)
      << " m, worst " << fixed(worst([](auto& r) { return r.odom_final_m; }), 3) << " m\n";
}

void convergenceLines(std::ostream& out, const std::string& name,
                      const std::vector<LocalizationRun>& runs) {
  const double limit = name == "global" ? 30.0 : 60.0;
  int within = 0;
  out << "  " << (name == "global" ? "convergence" : "recovery") << " times (s):";
  for (const LocalizationRun& r : runs) {
    out << ' ' << (r.converged_s < 0.0 ? std::string("never") : fixed(r.converged_s, 1));
    if (r.converged_s >= 0.0 && r.converged_s <= limit) ++within;
  }
  out << "\n  within " << limit << " s: " << within << "/" << runs.size() << "\n";
  if (name == "global")
    out << "  after convergence: RMSE mean "
        << fixed(meanOf(runs, [](auto& r) { return r.pf_rmse_m; }), 4) << " m\n";
}

void filterLines(std::ostream& out, const std::vector<LocalizationRun>& runs) {
  auto mean = [&](auto f) { return meanOf(runs, f); };
  out << "  filter: particles mean "
      << fixed(mean([](auto& r) { return r.filter.particles_mean; }), 0) << ", max "
      << worstOf(runs, [](auto& r) { return static_cast<double>(r.filter.particles_max); })
      << ", updates mean " << fixed(mean([](auto& r) { return double(r.filter.updates); }), 0)
      << ", recoveries mean " << fixed(mean([](auto& r) { return double(r.filter.recoveries); }), 1)
      << ", relocalizations mean "
      << fixed(mean([](auto& r) { return double(r.filter.relocalizations); }), 1)
      << ", wall time per update mean "
      << fixed(mean([](auto& r) { return r.filter.update_time_mean_s * 1e6; }), 0) << " us\n";
}

void memoryLines(std::ostream& out, const std::vector<LocalizationRun>& runs) {
  for (const LocalizationRun& r : runs) {
    out << "  resident memory: start " << fixed(r.rss_start_mb, 1) << " MB, end "
        << fixed(r.rss_end_mb, 1) << " MB\n  resident memory at each sim hour (MB):";
    for (double mb : r.rss_hourly_mb) out << ' ' << fixed(mb, 1);
    out << '\n';
  }
}

void writePlot(const OutputDirectory& out, const std::string& name,
               const std::vector<LocalizationRun>& runs) {
  ErrorPlot plot;
  plot.title = "localization error, " + name + " case: particle filter (solid) vs odometry (faint)";
  plot.y_label = "position error (m)";
  plot.y_max = name == "tracking" || name == "soak" ? 0.5 : 2.0;
  plot.threshold_lines = {0.05, 0.12, 0.25};
  plot.legend = {"one colour per seed; dashed red: 0.05, 0.12, 0.25 m"};
  int colour = 0;
  for (const LocalizationRun& r : runs) {
    PlotSeries pf, odom;
    for (const ErrorSample& e : r.series) {
      pf.t_s.push_back(e.t_s);
      pf.value.push_back(e.pf_m);
      odom.t_s.push_back(e.t_s);
      odom.value.push_back(e.odom_m);
    }
    pf.colour = odom.colour = colour++;
    odom.faint = true;
    plot.series.push_back(std::move(odom));
    plot.series.push_back(std::move(pf));
  }
  const std::string file = "localization_" + name + ".png";
  writeErrorPlotPng(plot, out.temporaryPath(file));
  out.commit(file);
}

}  // namespace

std::string localizationCaseSummary(const std::string& name,
                                    const std::vector<LocalizationRun>& runs,
                                    const LocalizationExperimentOptions& o) {
  std::ostringstream out;
  out << name << " (" << runs.size() << " seeds";
  if (name == "tracking" || name == "soak") out << " x " << o.minutes << " sim-min";
  out << "):\n";
  if (name == "tracking" || name == "soak" || name == "kidnapped") trackingLines(out, runs);
  if (name == "global" || name == "kidnapped") convergenceLines(out, name, runs);
  filterLines(out, runs);
  if (name == "soak") memoryLines(out, runs);
  return out.str();
}

std::vector<std::string> localizationOutputFiles(const LocalizationExperimentOptions& o) {
  std::vector<std::string> files{"localization_summary.txt", "localization_runs.csv",
                                 "localization_error.csv"};
  for (const std::string& c : o.cases) files.push_back("localization_" + c + ".png");
  return files;
}

std::string writeLocalizationOutputs(const std::vector<LocalizationRun>& all,
                                     const LocalizationExperimentOptions& o,
                                     const OutputDirectory& out) {
  std::string summary;
  for (const std::string& c : o.cases) {
    std::vector<LocalizationRun> runs;
    for (const LocalizationRun& r : all)
      if (r.case_name == c) runs.push_back(r);
    summary += localizationCaseSummary(c, runs, o);
    writePlot(out, c, runs);
  }
  out.writeText("localization_runs.csv", localizationRunsCsv(all));
  out.writeText("localization_error.csv", localizationErrorCsv(all));
  out.writeText("localization_summary.txt", summary);
  return summary;
}

}  // namespace marblebot::eval
