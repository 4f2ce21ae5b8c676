#include "marblebot/eval/control_experiment.h"

#include "marblebot/eval/interruption.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/report/charts.h"
#include "marblebot/runner/episode.h"

namespace marblebot::eval {
namespace {

constexpr double kWorldSizeM = 50.0;
constexpr double kWorldResolutionM = 0.1;
constexpr double kStartS = 0.2;  // the command starts after a short rest

std::string fmt(double v, const char* f = "%.4g") {
  char text[64];
  std::snprintf(text, sizeof text, f, v);
  return text;
}

// Sums the true motion of the command's kind from its first tick; notes the sum at its end.
class AchievedMotion final : public TickObserver {
 public:
  AchievedMotion(const CommandProfile& profile, std::int64_t end_tick, double dt_s)
      : first_tick_(profile.first_tick),
        end_tick_(end_tick),
        dt_s_(dt_s),
        is_turn_(profile.command.kind == TimedCommandKind::kTurn) {}
  std::string name() const override { return "achieved"; }
  void onTick(Episode& episode, const TickRecord& tick) override {
    const std::int64_t k = static_cast<std::int64_t>(tick.tick) - 1;  // the controller's tick
    const VelocityCommand v = episode.simulator().trueVelocity();
    if (k >= first_tick_) sum += (is_turn_ ? v.turn_rate_rad_s : v.speed_m_s) * dt_s_;
    if (k == end_tick_ - 1) at_end = sum;
  }
  double sum = 0.0, at_end = 0.0;

 private:
  std::int64_t first_tick_, end_tick_;
  double dt_s_;
  bool is_turn_;
};

struct Pass {  // one run of a profile and how it compares with the nominal robot's
  double e_end = 0, e_final = 0, scale_pct = 0;
  bool ok = false;
};

void addPass(ControlRow& row, const Pass& p, bool nominal_ok) {
  ++row.runs;
  row.within += p.ok;
  row.max_abs_scale_pct = std::max(row.max_abs_scale_pct, std::abs(p.scale_pct));
  if (!p.ok) ++(nominal_ok ? row.missed_wheel : row.missed_shaping);
  row.mean_abs_end += std::abs(p.e_end);
  row.mean_abs_final += std::abs(p.e_final);
  row.max_abs_end = std::max(row.max_abs_end, std::abs(p.e_end));
  row.max_abs_final = std::max(row.max_abs_final, std::abs(p.e_final));
}

std::string runCsvRow(const ControlRow& row, std::uint64_t seed, const Achieved& a, const Pass& p,
                      const Achieved& nominal, bool nominal_ok) {
  const TimedCommand& c = row.command;
  const bool is_turn = c.kind == TimedCommandKind::kTurn;
  const char* cause = p.ok ? "ok" : (nominal_ok ? "wheel_error" : "shaping");
  std::ostringstream out;
  out << (is_turn ? "turn," : "move,") << fmt(c.amount) << "," << (is_turn ? "deg," : "m,")
      << fmt(c.duration_s) << "," << profileShapeName(row.shape) << "," << row.wheels << "," << seed
      << "," << fmt(a.at_end, "%.6g") << "," << fmt(a.final, "%.6g") << "," << fmt(p.e_end, "%.6g")
      << "," << fmt(p.e_final, "%.6g") << "," << fmt(row.tolerance) << ","
      << fmt(nominal.final, "%.6g") << "," << fmt(p.scale_pct, "%.4f") << "," << cause << "\n";
  return out.str();
}

// The runs of one request, shape and wheel set: the same profile on the nominal robot first
// (what the shaping achieves), then each seed.
ControlRow runRow(const OccupancyGrid& world, const Config& base, const Config& ideal,
                  const OpenLoopPlanner& planner, const TimedCommand& c, ProfileShape shape,
                  const std::string& wheels, const ControlExperimentOptions& o,
                  std::ostringstream& runs_csv) {
  const CommandProfile profile = planner.plan(c, shape);
  const CommandProfile shaped = planner.plan(c, ProfileShape::kShaped);
  ControlRow row{c, shape, wheels};
  row.tolerance = controlTolerance(c);
  // A request is feasible when the shaped profile fits the limits; the naive command is run
  // on the same requests (and is itself within the limits there).
  row.feasible = shaped.feasible && profile.feasible;
  if (!row.feasible) return row;
  Config nominal = ideal;
  nominal.sim.seed = o.seed;
  const Achieved on_nominal = runControlProfile(world, nominal, profile);
  const bool nominal_ok = std::abs(on_nominal.at_end - c.amount) <= row.tolerance &&
                          std::abs(on_nominal.final - c.amount) <= row.tolerance;
  const int seeds = wheels == "ideal" ? 1 : o.seeds;
  // A stop request ends the row early too (a row of 1000 seeds runs for minutes); the row then
  // holds the seeds run so far and the experiment is marked incomplete.
  for (int s = 0; s < seeds && !stopRequested(o.stop_requested); ++s) {
    Config config = wheels == "ideal" ? ideal : base;
    config.sim.seed = o.seed + s;
    const Achieved a = runControlProfile(world, config, profile);
    Pass p;
    p.e_end = a.at_end - c.amount;
    p.e_final = a.final - c.amount;
    p.ok = std::abs(p.e_end) <= row.tolerance && std::abs(p.e_final) <= row.tolerance;
    // The run's systematic scale: the motion is linear in the wheel geometry, so the ratio to
    // the nominal robot's result is the per-run wheel / track error.
    p.scale_pct = on_nominal.final != 0.0 ? 100.0 * (a.final / on_nominal.final - 1.0) : 0.0;
    addPass(row, p, nominal_ok);
    runs_csv << runCsvRow(row, config.sim.seed, a, p, on_nominal, nominal_ok);
  }
  if (row.runs > 0) {
    row.mean_abs_end /= row.runs;
    row.mean_abs_final /= row.runs;
  }
  return row;
}

}  // namespace

void ControlExperimentOptions::validate() const {
  if (seeds < 1 || seeds > 1000)
    throw InputError("--seeds " + std::to_string(seeds) + ": expected 1..1000");
  for (double d : turn_durations_s)
    if (!(d >= 0.01) || d > 600)
      throw InputError("--turn-durations " + fmt(d) + ": expected in [0.01, 600] s");
  for (double d : move_durations_s)
    if (!(d >= 0.01) || d > 600)
      throw InputError("--move-durations " + fmt(d) + ": expected in [0.01, 600] s");
  for (double a : angles_deg)
    if (!std::isfinite(a) || std::abs(a) > 3600)
      throw InputError("--angles " + fmt(a) + ": expected |angle| <= 3600 deg");
  for (double d : distances_m)
    if (!std::isfinite(d) || std::abs(d) > 20)
      throw InputError("--distances " + fmt(d) + ": expected |distance| <= 20 m (the test world)");
}

OccupancyGrid emptyControlWorld() {
  const int cells = static_cast<int>(kWorldSizeM / kWorldResolutionM);
  OccupancyGrid world(cells, cells, kWorldResolutionM, {0.0, 0.0});
  for (int i = 0; i < cells; ++i)  // a closed border of wall cells
    for (CellIndex c :
         {CellIndex{i, 0}, CellIndex{i, cells - 1}, CellIndex{0, i}, CellIndex{cells - 1, i}})
      world.set(c, CellState::kOccupied);
  return world;
}

double controlTolerance(const TimedCommand& c) {
  return std::max(0.01 * std::abs(c.amount), c.kind == TimedCommandKind::kTurn ? 1.0 : 0.02);
}

Achieved runControlProfile(const OccupancyGrid& world, const Config& config,
                           const CommandProfile& profile) {
  OpenLoopController controller({profile});
  const std::int64_t end = controller.endTick();
  const std::int64_t settle = std::llround(config.control.settle_s / config.sim.dt_s);
  EpisodeSpec spec;
  spec.grid = &world;
  spec.config = config;
  spec.start = {kWorldSizeM / 2, kWorldSizeM / 2, 0.0};
  spec.max_ticks = static_cast<std::uint64_t>(std::max<std::int64_t>(0, end + settle));
  Episode episode(spec, std::make_unique<OpenLoopBehaviour>(std::move(controller)));
  AchievedMotion motion(profile, end, config.sim.dt_s);
  episode.addObserver(motion);
  episode.run();
  Achieved a{motion.at_end, motion.sum};
  if (profile.command.kind == TimedCommandKind::kTurn)
    a.at_end = radToDeg(a.at_end), a.final = radToDeg(a.final);
  return a;
}

// Ctrl-C: the requests with all their rows (shape x wheels) are kept, the charts need them whole.
ControlResults stoppedEarly(ControlResults& results, std::string runs_csv) {
  constexpr std::size_t kRowsPerRequest = 4;
  const std::size_t done = results.rows.size() / kRowsPerRequest;
  results.rows.resize(done * kRowsPerRequest);
  results.grid.resize(done);
  results.runs_csv = std::move(runs_csv);
  results.completed = false;
  return results;
}

ControlResults runControlExperiment(const Config& config, const ControlExperimentOptions& o) {
  Config base = config;
  base.marbles.count = 0;
  base.lidar.rate_hz = 1.0;  // the lidar plays no part here
  Config ideal = base;
  ideal.odometry.wheel_radius_error_stddev = 0.0;
  ideal.odometry.track_width_error_stddev = 0.0;
  const OccupancyGrid world = emptyControlWorld();
  const OpenLoopPlanner planner(base.robot, base.motor, base.sim.dt_s, base.control.settle_s);
  ControlResults results;
  for (double a : o.angles_deg)
    for (double d : o.turn_durations_s)
      results.grid.push_back({TimedCommandKind::kTurn, a, d, kStartS});
  for (double m : o.distances_m)
    for (double d : o.move_durations_s)
      results.grid.push_back({TimedCommandKind::kMove, m, d, kStartS});
  std::ostringstream runs_csv;
  runs_csv << "kind,amount,unit,duration_s,shape,wheels,seed,achieved_at_end,achieved_final,"
              "error_at_end,error_final,tolerance,nominal_final,wheel_scale_error_pct,cause\n";
  for (const TimedCommand& c : results.grid)
    for (ProfileShape shape : {ProfileShape::kShaped, ProfileShape::kNaive})
      for (const char* wheels : {"default", "ideal"}) {
        if (stopRequested(o.stop_requested)) return stoppedEarly(results, runs_csv.str());
        results.rows.push_back(runRow(world, base, ideal, planner, c, shape, wheels, o, runs_csv));
      }
  results.runs_csv = runs_csv.str();
  return results;
}

std::string controlSummaryCsv(const ControlResults& results) {
  std::ostringstream summary;
  summary << "kind,amount,unit,duration_s,shape,wheels,feasible,runs,within_tolerance,"
             "mean_abs_error_at_end,max_abs_error_at_end,mean_abs_error_final,"
             "max_abs_error_final,tolerance,missed_wheel_error,missed_shaping,"
             "max_abs_wheel_scale_error_pct\n";
  for (const ControlRow& r : results.rows) {
    const bool is_turn = r.command.kind == TimedCommandKind::kTurn;
    summary << (is_turn ? "turn," : "move,") << fmt(r.command.amount) << ","
            << (is_turn ? "deg," : "m,") << fmt(r.command.duration_s) << ","
            << profileShapeName(r.shape) << "," << r.wheels << "," << (r.feasible ? 1 : 0) << ","
            << r.runs << "," << r.within << "," << fmt(r.mean_abs_end) << "," << fmt(r.max_abs_end)
            << "," << fmt(r.mean_abs_final) << "," << fmt(r.max_abs_final) << ","
            << fmt(r.tolerance) << "," << r.missed_wheel << "," << r.missed_shaping << ","
            << fmt(r.max_abs_scale_pct) << "\n";
  }
  return summary.str();
}

std::string controlTableText(const ControlResults& results, bool with_rows) {
  std::string text =
      "kind  amount  dur_s  shape   wheels   runs  within  mean|err|end  max|err|end  "
      "mean|err|final  max|err|final  tol\n";
  if (!with_rows) return text;
  for (const ControlRow& r : results.rows) {
    const bool is_turn = r.command.kind == TimedCommandKind::kTurn;
    char line[256];
    if (!r.feasible)
      std::snprintf(line, sizeof line, "%-4s  %6g  %5g  %-6s  %-7s  infeasible\n",
                    is_turn ? "turn" : "move", r.command.amount, r.command.duration_s,
                    profileShapeName(r.shape), r.wheels.c_str());
    else
      std::snprintf(line, sizeof line,
                    "%-4s  %6g  %5g  %-6s  %-7s  %4d  %6d  %12.4g  %11.4g  %14.4g  %13.4g  %g\n",
                    is_turn ? "turn" : "move", r.command.amount, r.command.duration_s,
                    profileShapeName(r.shape), r.wheels.c_str(), r.runs, r.within, r.mean_abs_end,
                    r.max_abs_end, r.mean_abs_final, r.max_abs_final, r.tolerance);
    text += line;
  }
  return text;
}

std::string controlTotalsText(const ControlResults& results, const Config& config) {
  // [shape][wheels][runs, within, missed from the wheel error, missed from shaping]
  int totals[2][2][4] = {};
  double max_scale_pct[2] = {};  // [turn, move], shaped runs with the default wheels
  for (const ControlRow& r : results.rows) {
    const bool is_turn = r.command.kind == TimedCommandKind::kTurn;
    const int s = r.shape == ProfileShape::kShaped ? 0 : 1, w = r.wheels == "ideal" ? 1 : 0;
    totals[s][w][0] += r.runs;
    totals[s][w][1] += r.within;
    totals[s][w][2] += r.missed_wheel;
    totals[s][w][3] += r.missed_shaping;
    if (s == 0 && w == 0)
      max_scale_pct[is_turn ? 0 : 1] =
          std::max(max_scale_pct[is_turn ? 0 : 1], r.max_abs_scale_pct);
  }
  std::ostringstream out;
  for (int s = 0; s < 2; ++s)
    for (int w = 0; w < 2; ++w)
      out << (s == 0 ? "shaped" : "naive ") << " " << (w == 0 ? "default wheels" : "ideal wheels  ")
          << ": " << totals[s][w][1] << "/" << totals[s][w][0]
          << " runs within tolerance (at the end and settled); misses: " << totals[s][w][2]
          << " from the per-run wheel error, " << totals[s][w][3] << " from shaping\n";
  // The per-run systematic error the open-loop command cannot see (simulator: each wheel radius
  // and the track scaled by 1 + N(0, stddev)). A turn scales by (r_l + r_r) / 2r / (T / T0),
  // a move by (r_l + r_r) / 2r, to first order.
  const double sr = config.odometry.wheel_radius_error_stddev;
  const double st = config.odometry.track_width_error_stddev;
  const double sigma_turn = std::sqrt(st * st + sr * sr / 2.0), sigma_move = sr / std::sqrt(2.0);
  auto beyond = [](double sigma) {
    return sigma > 0 ? std::erfc(0.01 / (sigma * std::sqrt(2.0))) : 0.0;
  };
  out << "per-run wheel error (odometry.*_error_stddev): turn scale sigma "
      << fmt(100 * sigma_turn, "%.2f") << "% (beyond 1% in "
      << fmt(100 * beyond(sigma_turn), "%.1f") << "% of runs), move scale sigma "
      << fmt(100 * sigma_move, "%.2f") << "% (beyond 1% in "
      << fmt(100 * beyond(sigma_move), "%.2g") << "%); largest seen here: turn "
      << fmt(max_scale_pct[0], "%.2f") << "%, move " << fmt(max_scale_pct[1], "%.2f") << "%\n";
  return out.str();
}

std::vector<std::string> controlOutputFiles() {
  return {"control_summary.csv", "control_runs.csv", "control.png"};
}

void writeControlOutputs(const ControlResults& results, const OutputDirectory& out) {
  out.writeText("control_runs.csv", results.runs_csv);
  out.writeText("control_summary.csv", controlSummaryCsv(results));
  BarChart chart;
  chart.title = "eval control: max |error| at the command's end / tolerance (1% or 1 deg / 2 cm)";
  chart.y_label = "error / tolerance (log)";
  chart.log_scale = true;
  chart.reference_line = 1.0;
  ChartSeries series[4] = {{"shaped, default wheels", {}},
                           {"shaped, ideal wheels", {}},
                           {"naive, default wheels", {}},
                           {"naive, ideal wheels", {}}};
  for (const TimedCommand& c : results.grid) {
    const bool is_turn = c.kind == TimedCommandKind::kTurn;
    chart.categories.push_back(std::string(is_turn ? "turn " : "move ") + fmt(c.amount) +
                               (is_turn ? " deg " : " m ") + fmt(c.duration_s) + " s");
    for (const ControlRow& r : results.rows) {
      if (r.command.kind != c.kind || r.command.amount != c.amount ||
          r.command.duration_s != c.duration_s)
        continue;
      const int index = (r.shape == ProfileShape::kShaped ? 0 : 2) + (r.wheels == "ideal" ? 1 : 0);
      series[index].values.push_back(
          r.feasible ? std::max(r.max_abs_end, 1e-4 * r.tolerance) / r.tolerance : NAN);
    }
  }
  chart.series.assign(std::begin(series), std::end(series));
  writeBarChartPng(chart, out.temporaryPath("control.png"));
  out.commit("control.png");
}

}  // namespace marblebot::eval
