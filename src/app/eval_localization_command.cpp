// `marblebot eval localization`: the seed's journal A3 redone over seeds (issue #5). The
// simulator drives the robot with the wander behaviour; the particle filter and raw odometry
// estimate its pose; ground truth (read here only, for evaluation) scores them. Cases:
//   tracking   from the known start (the seed's case), --minutes of sim time per seed;
//   global     from a uniform start over free space, --global-seconds per seed;
//   kidnapped  tracking, then the robot is teleported at --kidnap-at s, --kidnap-seconds more;
//   soak       one long run (--minutes, e.g. 1440 for 24 h) with resident memory sampled.
// Outputs in --out: localization_runs.csv (one row per case and seed), localization_error.csv
// (errors at 1 Hz), localization_<case>.png (error over time), localization_summary.txt.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/localization/error_plot.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/mission/wander.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/runner/run.h"
#include "marblebot/sim/simulator.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

// Acceptance bounds of issue #5 (the closing note reports against them).
constexpr double kConvergedPositionM = 0.25;
constexpr double kConvergedHeadingDeg = 10.0;
constexpr double kConvergedHoldS = 10.0;  ///< error must stay within the bound this long

struct EvalLocalizationOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::vector<std::string> overrides;
  std::string out_dir = "out/eval-localization";
  std::vector<std::string> cases{"tracking", "global", "kidnapped"};
  int runs = 10;
  unsigned long long first_seed = 1;
  double minutes = 10.0;
  double global_seconds = 60.0;
  double kidnap_at_s = 120.0;
  double kidnap_seconds = 120.0;
  bool quiet = false;
};

struct ErrorSample {
  double t_s = 0.0;
  double pf_m = 0.0, pf_heading_deg = 0.0, odom_m = 0.0;
  double pf_inlier_fraction = 0.0;  ///< the filter's fit measure at its last update
};

struct RunResult {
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

double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return static_cast<double>(pages_resident) * 4096.0 / (1024.0 * 1024.0);
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t i = static_cast<std::size_t>(
      std::min<double>(values.size() - 1, std::ceil(fraction * values.size()) - 1));
  return values[i];
}

double rms(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

// First time >= from_s at which the error is within the bounds and stays so for
// kConvergedHoldS (or to the end of the run); -1 if never. Samples at 10 Hz.
double convergenceTime(const std::vector<ErrorSample>& s, double from_s, bool check_heading) {
  double candidate = -1.0;
  for (const ErrorSample& e : s) {
    if (e.t_s < from_s) continue;
    const bool ok = e.pf_m <= kConvergedPositionM &&
                    (!check_heading || e.pf_heading_deg <= kConvergedHeadingDeg);
    if (!ok) {
      candidate = -1.0;
    } else if (candidate < 0.0) {
      candidate = e.t_s;
    } else if (e.t_s - candidate >= kConvergedHoldS) {
      return candidate - from_s;
    }
  }
  return candidate >= 0.0 ? candidate - from_s : -1.0;
}

// A random pose with room for the robot (clearance 0.7 m), at least `min_distance_m` from
// `away_from`: kidnapping targets and the starts of the global case.
Pose2 randomPlace(const OccupancyGrid& grid, const DistanceField& field, const Pose2& away_from,
                  double min_distance_m, RandomStream& random) {
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const CellIndex c{static_cast<int>(random.uniformIndex(grid.cols())),
                      static_cast<int>(random.uniformIndex(grid.rows()))};
    if (!grid.isFree(c) || field.at(c) < 0.7) continue;
    const Point2 p = grid.cellCentre(c);
    if (std::hypot(p.x - away_from.x, p.y - away_from.y) < min_distance_m) continue;
    return {p.x, p.y, random.uniform(-kPi, kPi)};
  }
  throw RunError("eval localization: no free place to teleport the robot to");
}

RunResult runOne(const std::string& case_name, std::uint64_t seed, const Config& base,
                 const LoadedMap& map, const DistanceField& field,
                 const EvalLocalizationOptions& o) {
  Config config = base;
  config.sim.seed = seed;
  // Tracking, kidnapped and soak start at the map's start; the global case starts at a random
  // place per seed (the map's start is the mouth of a 70 m corridor that looks, for a minute
  // of driving, like the perpendicular one: see the closing note of issue #5).
  Pose2 start = chooseStartPose(std::nullopt, map, field, config.robot.radius_m);
  if (case_name == "global") {
    RandomStream start_random(seed, "global-start");
    start = randomPlace(map.grid, field, start, 0.0, start_random);
  }
  RunResult result;
  result.case_name = case_name;
  result.seed = seed;
  double duration_s = o.minutes * 60.0;
  if (case_name == "global") duration_s = o.global_seconds;
  if (case_name == "kidnapped") duration_s = o.kidnap_at_s + o.kidnap_seconds;

  Simulator sim(map.grid, config, start);
  MonteCarloLocalizer filter(map.grid, config.localization, deriveSeed(seed, "localization"));
  ReactiveWander wander(config.wander, config.robot, RandomStream(seed, "behaviour"));
  RandomStream kidnap_random(seed, "kidnap");
  if (case_name == "global") {
    filter.initialiseGlobal();
  } else {
    filter.initialiseAt(start,
                        diagonalCovariance(config.localization.initial_stddev_m,
                                           config.localization.initial_stddev_m,
                                           degToRad(config.localization.initial_stddev_deg)));
  }
  result.rss_start_mb = residentMegabytes();

  // Error samples at 10 Hz; at 1 Hz in the soak, whose 24 h at 10 Hz held 35 MB of samples
  // and made the process grow by that much (the filter's own memory is what the soak measures).
  std::vector<ErrorSample> samples;
  VelocityCommand command{};
  bool kidnapped = false;
  const auto ticks = static_cast<std::uint64_t>(std::llround(duration_s / config.sim.dt_s));
  const double sample_interval_s = case_name == "soak" ? 1.0 : 0.1;
  const std::uint64_t sample_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(sample_interval_s / config.sim.dt_s)));
  const std::uint64_t hour_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(3600.0 / config.sim.dt_s)));
  for (std::uint64_t tick = 1; tick <= ticks; ++tick) {
    const StepResult step = sim.step(command);
    filter.addOdometry(step.odometry);
    if (step.scan) {
      filter.addScan(*step.scan);
      command = wander.decide(*step.scan);
    }
    if (case_name == "kidnapped" && !kidnapped && step.time_s >= o.kidnap_at_s) {
      sim.teleport(randomPlace(map.grid, field, sim.truePose(), 10.0, kidnap_random));
      kidnapped = true;
    }
    if (tick % hour_every == 0) result.rss_hourly_mb.push_back(residentMegabytes());
    if (tick % sample_every != 0) continue;
    const Pose2 truth = sim.truePose();
    const Pose2 estimate = filter.estimate();
    const Pose2 odometry = start.compose(step.odometry.pose);
    samples.push_back({step.time_s, distance(truth, estimate),
                       std::abs(radToDeg(angleDifference(estimate.theta, truth.theta))),
                       distance(truth, odometry), filter.lastEstimate().beam_inlier_fraction});
  }
  result.sim_s = sim.time();
  result.rss_end_mb = residentMegabytes();
  result.filter = filter.summary();

  // Statistics: tracking and soak over the whole run; global after convergence; kidnapped
  // before the kidnapping (the recovery time is its own figure).
  if (case_name == "global") result.converged_s = convergenceTime(samples, 0.0, true);
  if (case_name == "kidnapped") result.converged_s = convergenceTime(samples, o.kidnap_at_s, false);
  std::vector<double> pf, heading, odom;
  for (const ErrorSample& e : samples) {
    if (case_name == "global" && (result.converged_s < 0.0 || e.t_s < result.converged_s)) continue;
    if (case_name == "kidnapped" && e.t_s >= o.kidnap_at_s) continue;
    pf.push_back(e.pf_m);
    heading.push_back(e.pf_heading_deg);
    odom.push_back(e.odom_m);
  }
  result.pf_rmse_m = rms(pf);
  result.pf_p95_m = percentile(pf, 0.95);
  result.pf_max_m = pf.empty() ? 0.0 : *std::max_element(pf.begin(), pf.end());
  result.pf_heading_rmse_deg = rms(heading);
  result.odom_rmse_m = rms(odom);
  result.odom_final_m = samples.empty() ? 0.0 : samples.back().odom_m;
  const auto per_second = static_cast<std::size_t>(std::lround(1.0 / sample_interval_s));
  for (std::size_t i = 0; i < samples.size(); i += per_second) result.series.push_back(samples[i]);
  return result;
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string runsCsv(const std::vector<RunResult>& results) {
  std::ostringstream out;
  out << "case,seed,sim_s,pf_rmse_m,pf_p95_m,pf_max_m,pf_heading_rmse_deg,odom_rmse_m,"
         "odom_final_m,converged_s,updates,resamples,recoveries,injected,relocalizations,collapses,"
         "particles_min,particles_mean,particles_max,update_mean_us_wall,rss_start_mb,"
         "rss_end_mb\n";
  for (const RunResult& r : results) {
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

std::string errorCsv(const std::vector<RunResult>& results) {
  std::ostringstream out;
  out << "case,seed,t_s,pf_error_m,pf_heading_error_deg,odom_error_m,pf_inlier_fraction\n";
  for (const RunResult& r : results)
    for (const ErrorSample& e : r.series)
      out << r.case_name << ',' << r.seed << ',' << fixed(e.t_s, 1) << ',' << fixed(e.pf_m, 4)
          << ',' << fixed(e.pf_heading_deg, 3) << ',' << fixed(e.odom_m, 3) << ','
          << fixed(e.pf_inlier_fraction, 3) << '\n';
  return out.str();
}

// One line per case with the acceptance figures of issue #5.
std::string caseSummary(const std::string& name, const std::vector<RunResult>& runs,
                        const EvalLocalizationOptions& o) {
  std::ostringstream out;
  const std::size_t n = runs.size();
  auto mean = [&](auto field) {
    double sum = 0.0;
    for (const RunResult& r : runs) sum += field(r);
    return n ? sum / n : 0.0;
  };
  auto worst = [&](auto field) {
    double w = 0.0;
    for (const RunResult& r : runs) w = std::max(w, field(r));
    return w;
  };
  out << name << " (" << n << " seeds";
  if (name == "tracking" || name == "soak") out << " x " << o.minutes << " sim-min";
  out << "):\n";
  if (name == "tracking" || name == "soak" || name == "kidnapped") {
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
  if (name == "global" || name == "kidnapped") {
    const double limit = name == "global" ? 30.0 : 60.0;
    int within = 0;
    out << "  " << (name == "global" ? "convergence" : "recovery") << " times (s):";
    for (const RunResult& r : runs) {
      out << ' ' << (r.converged_s < 0.0 ? std::string("never") : fixed(r.converged_s, 1));
      if (r.converged_s >= 0.0 && r.converged_s <= limit) ++within;
    }
    out << "\n  within " << limit << " s: " << within << "/" << n << "\n";
    if (name == "global")
      out << "  after convergence: RMSE mean "
          << fixed(mean([](auto& r) { return r.pf_rmse_m; }), 4) << " m\n";
  }
  out << "  filter: particles mean "
      << fixed(mean([](auto& r) { return r.filter.particles_mean; }), 0) << ", max "
      << worst([](auto& r) { return static_cast<double>(r.filter.particles_max); })
      << ", updates mean " << fixed(mean([](auto& r) { return double(r.filter.updates); }), 0)
      << ", recoveries mean " << fixed(mean([](auto& r) { return double(r.filter.recoveries); }), 1)
      << ", relocalizations mean "
      << fixed(mean([](auto& r) { return double(r.filter.relocalizations); }), 1)
      << ", wall time per update mean "
      << fixed(mean([](auto& r) { return r.filter.update_time_mean_s * 1e6; }), 0) << " us\n";
  if (name == "soak")
    for (const RunResult& r : runs) {
      out << "  resident memory: start " << fixed(r.rss_start_mb, 1) << " MB, end "
          << fixed(r.rss_end_mb, 1) << " MB\n  resident memory at each sim hour (MB):";
      for (double mb : r.rss_hourly_mb) out << ' ' << fixed(mb, 1);
      out << '\n';
    }
  return out.str();
}

void writePlot(const OutputDirectory& out, const std::string& name,
               const std::vector<RunResult>& runs) {
  ErrorPlot plot;
  plot.title = "localization error, " + name + " case: particle filter (solid) vs odometry (faint)";
  plot.y_label = "position error (m)";
  plot.y_max = name == "tracking" || name == "soak" ? 0.5 : 2.0;
  plot.threshold_lines = {0.05, 0.12, 0.25};
  plot.legend = {"one colour per seed; dashed red: 0.05, 0.12, 0.25 m"};
  int colour = 0;
  for (const RunResult& r : runs) {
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

int runEvalLocalization(const EvalLocalizationOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.runs < 1 || o.runs > 10000) throw InputError("--runs: expected an integer in [1, 10000]");
  if (!(o.minutes > 0.0 && o.minutes <= 1e5)) throw InputError("--minutes: expected (0, 1e5]");
  for (const std::string& c : o.cases)
    if (c != "tracking" && c != "global" && c != "kidnapped" && c != "soak")
      throw InputError("--cases " + c + ": expected tracking, global, kidnapped or soak");
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, config.robot.radius_m);

  std::vector<std::string> files{"localization_summary.txt", "localization_runs.csv",
                                 "localization_error.csv"};
  for (const std::string& c : o.cases) files.push_back("localization_" + c + ".png");
  const OutputDirectory out(o.out_dir, files);
  std::vector<RunResult> all;
  std::string summary;
  for (const std::string& c : o.cases) {
    std::vector<RunResult> runs;
    const int count = c == "soak" ? 1 : o.runs;
    for (int i = 0; i < count; ++i) {
      runs.push_back(runOne(c, o.first_seed + i, config, map, field, o));
      if (!o.quiet)
        std::cerr << "eval localization: " << c << " seed " << runs.back().seed << ": rmse "
                  << fixed(runs.back().pf_rmse_m, 3) << " m, converged "
                  << fixed(runs.back().converged_s, 1) << " s, odom final "
                  << fixed(runs.back().odom_final_m, 2) << " m\n";
    }
    summary += caseSummary(c, runs, o);
    writePlot(out, c, runs);
    all.insert(all.end(), runs.begin(), runs.end());
  }
  out.writeText("localization_runs.csv", runsCsv(all));
  out.writeText("localization_error.csv", errorCsv(all));
  out.writeText("localization_summary.txt", summary);
  std::cout << summary;
  return 0;
}

}  // namespace

Subcommand addEvalLocalizationCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand("localization", "Particle filter vs odometry (journal A3)");
  auto options = std::make_shared<EvalLocalizationOptions>();
  EvalLocalizationOptions& o = *options;
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--cases", o.cases, "Cases: tracking global kidnapped soak")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--runs", o.runs, "Seeds per case (soak: always 1)")->capture_default_str();
  cmd->add_option("--first-seed", o.first_seed, "First seed; runs use first..first+runs-1")
      ->capture_default_str();
  cmd->add_option("--minutes", o.minutes, "Sim minutes per tracking / soak run")
      ->capture_default_str();
  cmd->add_option("--global-seconds", o.global_seconds, "Sim seconds per global run")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--kidnap-at", o.kidnap_at_s, "Sim second of the kidnapping")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--kidnap-seconds", o.kidnap_seconds, "Sim seconds after the kidnapping")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "No per-run lines on stderr");
  return {cmd, [options] { return runEvalLocalization(*options); }};
}

}  // namespace marblebot::app
