// `marblebot eval control`: journal A2 redone (issue #4). A grid of turns and moves over a
// range of durations, each run in an empty 50 x 50 m world from rest, for the shaped profile
// and for the seed's naive constant-velocity command, with the default config (each seed has
// its own true wheel radii and track: errors the open-loop controller cannot know) and with
// those errors set to 0. The achieved amount comes from ground truth at the command's end and
// control.settle_s later. Table on stdout, control_runs.csv, control_summary.csv, control.png.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "marblebot/control/chart.h"
#include "marblebot/control/open_loop.h"
#include "marblebot/core/error.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/sim/simulator.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

constexpr double kWorldSizeM = 50.0;
constexpr double kWorldResolutionM = 0.1;
constexpr double kStartS = 0.2;  // the command starts after a short rest

struct EvalControlOptions {
  std::vector<double> angles_deg = {10, 45, 80, 90, 180, 360};
  std::vector<double> turn_durations_s = {1, 2, 4, 8};
  std::vector<double> distances_m = {0.5, 2, 6, 20};
  std::vector<double> move_durations_s = {1, 2, 5, 10, 20, 30};
  int seeds = 5;
  unsigned long long seed = 1;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-control";
  bool quiet = false;
};

struct Achieved {
  double at_end = 0.0;
  double final = 0.0;
};

Achieved runOne(const OccupancyGrid& world, const Config& config, const CommandProfile& profile) {
  Simulator sim(world, config, {kWorldSizeM / 2, kWorldSizeM / 2, 0.0});
  const OpenLoopController controller({profile});
  const std::int64_t end = controller.endTick();
  const std::int64_t settle = std::llround(config.control.settle_s / config.sim.dt_s);
  const bool is_turn = profile.command.kind == TimedCommandKind::kTurn;
  Achieved a;
  double sum = 0.0;
  for (std::int64_t k = 0; k < end + settle; ++k) {
    sim.step(controller.command(k));
    const VelocityCommand v = sim.trueVelocity();
    if (k >= profile.first_tick)
      sum += (is_turn ? v.turn_rate_rad_s : v.speed_m_s) * config.sim.dt_s;
    if (k == end - 1) a.at_end = sum;
  }
  a.final = sum;
  if (is_turn) a.at_end = radToDeg(a.at_end), a.final = radToDeg(a.final);
  return a;
}

struct Row {
  TimedCommand command;
  ProfileShape shape;
  std::string wheels;  // "default" or "ideal"
  bool feasible = true;
  int runs = 0, within = 0;
  double mean_abs_end = 0, max_abs_end = 0, mean_abs_final = 0, max_abs_final = 0;
  double tolerance = 0;
  // Default wheels only: misses split by cause. A miss is the wheel error's when the same
  // profile on the nominal robot is within tolerance (the shaping is right) and the run's
  // error is its systematic scale times the request; a miss of the nominal robot is shaping's.
  int missed_wheel = 0, missed_shaping = 0;
  double max_abs_scale_pct = 0;  ///< largest |achieved / achieved on the nominal robot - 1| (%)
};

std::string fmt(double v, const char* f = "%.4g") {
  char text[64];
  std::snprintf(text, sizeof text, f, v);
  return text;
}

int runEvalControl(const EvalControlOptions& o) {
  if (o.seeds < 1 || o.seeds > 1000)
    throw InputError("--seeds " + std::to_string(o.seeds) + ": expected 1..1000");
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  for (double d : o.turn_durations_s)
    if (!(d >= 0.01) || d > 600)
      throw InputError("--turn-durations " + fmt(d) + ": expected in [0.01, 600] s");
  for (double d : o.move_durations_s)
    if (!(d >= 0.01) || d > 600)
      throw InputError("--move-durations " + fmt(d) + ": expected in [0.01, 600] s");
  for (double a : o.angles_deg)
    if (!std::isfinite(a) || std::abs(a) > 3600)
      throw InputError("--angles " + fmt(a) + ": expected |angle| <= 3600 deg");
  for (double d : o.distances_m)
    if (!std::isfinite(d) || std::abs(d) > 20)
      throw InputError("--distances " + fmt(d) + ": expected |distance| <= 20 m (the test world)");
  Config base = loadConfig(resolveDataPath(o.config_path), o.overrides);
  base.marbles.count = 0;
  base.lidar.rate_hz = 1.0;  // the lidar plays no part here
  Config ideal = base;
  ideal.odometry.wheel_radius_error_stddev = 0.0;
  ideal.odometry.track_width_error_stddev = 0.0;
  const int cells = static_cast<int>(kWorldSizeM / kWorldResolutionM);
  OccupancyGrid world(cells, cells, kWorldResolutionM, {0.0, 0.0});
  for (int i = 0; i < cells; ++i)  // a closed border of wall cells
    for (CellIndex c :
         {CellIndex{i, 0}, CellIndex{i, cells - 1}, CellIndex{0, i}, CellIndex{cells - 1, i}})
      world.set(c, CellState::kOccupied);
  const OpenLoopPlanner planner(base.robot, base.motor, base.sim.dt_s, base.control.settle_s);
  const OutputDirectory out(o.out_dir, {"control_summary.csv", "control_runs.csv", "control.png"});

  std::vector<TimedCommand> grid;
  for (double a : o.angles_deg)
    for (double d : o.turn_durations_s) grid.push_back({TimedCommandKind::kTurn, a, d, kStartS});
  for (double m : o.distances_m)
    for (double d : o.move_durations_s) grid.push_back({TimedCommandKind::kMove, m, d, kStartS});

  std::ostringstream runs_csv;
  runs_csv << "kind,amount,unit,duration_s,shape,wheels,seed,achieved_at_end,achieved_final,"
              "error_at_end,error_final,tolerance,nominal_final,wheel_scale_error_pct,cause\n";
  std::vector<Row> rows;
  for (const TimedCommand& c : grid) {
    const bool is_turn = c.kind == TimedCommandKind::kTurn;
    const double tolerance = std::max(0.01 * std::abs(c.amount), is_turn ? 1.0 : 0.02);
    for (ProfileShape shape : {ProfileShape::kShaped, ProfileShape::kNaive}) {
      const CommandProfile profile = planner.plan(c, shape);
      const CommandProfile shaped = planner.plan(c, ProfileShape::kShaped);
      for (const char* wheels : {"default", "ideal"}) {
        Row row{c, shape, wheels};
        row.tolerance = tolerance;
        // A request is feasible when the shaped profile fits the limits; the naive command is
        // run on the same requests (and is itself within the limits there).
        row.feasible = shaped.feasible && profile.feasible;
        if (row.feasible) {
          // The same profile on the nominal robot (wheel errors 0): what the shaping achieves.
          Config nominal = ideal;
          nominal.sim.seed = o.seed;
          const Achieved on_nominal = runOne(world, nominal, profile);
          const bool nominal_ok = std::abs(on_nominal.at_end - c.amount) <= tolerance &&
                                  std::abs(on_nominal.final - c.amount) <= tolerance;
          const int seeds = std::string(wheels) == "ideal" ? 1 : o.seeds;
          for (int s = 0; s < seeds; ++s) {
            Config config = std::string(wheels) == "ideal" ? ideal : base;
            config.sim.seed = o.seed + s;
            const Achieved a = runOne(world, config, profile);
            const double e_end = a.at_end - c.amount, e_final = a.final - c.amount;
            ++row.runs;
            const bool ok = std::abs(e_end) <= tolerance && std::abs(e_final) <= tolerance;
            row.within += ok;
            // The run's systematic scale: the motion is linear in the wheel geometry, so the
            // ratio to the nominal robot's result is the per-run wheel / track error.
            const double scale_pct =
                on_nominal.final != 0.0 ? 100.0 * (a.final / on_nominal.final - 1.0) : 0.0;
            row.max_abs_scale_pct = std::max(row.max_abs_scale_pct, std::abs(scale_pct));
            const char* cause = ok ? "ok" : (nominal_ok ? "wheel_error" : "shaping");
            if (!ok) ++(nominal_ok ? row.missed_wheel : row.missed_shaping);
            row.mean_abs_end += std::abs(e_end);
            row.mean_abs_final += std::abs(e_final);
            row.max_abs_end = std::max(row.max_abs_end, std::abs(e_end));
            row.max_abs_final = std::max(row.max_abs_final, std::abs(e_final));
            runs_csv << (is_turn ? "turn," : "move,") << fmt(c.amount) << ","
                     << (is_turn ? "deg," : "m,") << fmt(c.duration_s) << ","
                     << profileShapeName(shape) << "," << wheels << "," << config.sim.seed << ","
                     << fmt(a.at_end, "%.6g") << "," << fmt(a.final, "%.6g") << ","
                     << fmt(e_end, "%.6g") << "," << fmt(e_final, "%.6g") << "," << fmt(tolerance)
                     << "," << fmt(on_nominal.final, "%.6g") << "," << fmt(scale_pct, "%.4f") << ","
                     << cause << "\n";
          }
          row.mean_abs_end /= row.runs;
          row.mean_abs_final /= row.runs;
        }
        rows.push_back(row);
      }
    }
  }
  std::ostringstream summary;
  summary << "kind,amount,unit,duration_s,shape,wheels,feasible,runs,within_tolerance,"
             "mean_abs_error_at_end,max_abs_error_at_end,mean_abs_error_final,"
             "max_abs_error_final,tolerance,missed_wheel_error,missed_shaping,"
             "max_abs_wheel_scale_error_pct\n";
  std::cout << "kind  amount  dur_s  shape   wheels   runs  within  mean|err|end  max|err|end  "
               "mean|err|final  max|err|final  tol\n";
  // [shape][wheels][runs, within, missed from the wheel error, missed from shaping]
  int totals[2][2][4] = {};
  double max_scale_pct[2] = {};  // [turn, move], shaped runs with the default wheels
  for (const Row& r : rows) {
    const bool is_turn = r.command.kind == TimedCommandKind::kTurn;
    summary << (is_turn ? "turn," : "move,") << fmt(r.command.amount) << ","
            << (is_turn ? "deg," : "m,") << fmt(r.command.duration_s) << ","
            << profileShapeName(r.shape) << "," << r.wheels << "," << (r.feasible ? 1 : 0) << ","
            << r.runs << "," << r.within << "," << fmt(r.mean_abs_end) << "," << fmt(r.max_abs_end)
            << "," << fmt(r.mean_abs_final) << "," << fmt(r.max_abs_final) << ","
            << fmt(r.tolerance) << "," << r.missed_wheel << "," << r.missed_shaping << ","
            << fmt(r.max_abs_scale_pct) << "\n";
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
    if (!o.quiet) std::cout << line;
    const int s = r.shape == ProfileShape::kShaped ? 0 : 1, w = r.wheels == "ideal" ? 1 : 0;
    totals[s][w][0] += r.runs;
    totals[s][w][1] += r.within;
    totals[s][w][2] += r.missed_wheel;
    totals[s][w][3] += r.missed_shaping;
    if (s == 0 && w == 0)
      max_scale_pct[is_turn ? 0 : 1] =
          std::max(max_scale_pct[is_turn ? 0 : 1], r.max_abs_scale_pct);
  }
  for (int s = 0; s < 2; ++s)
    for (int w = 0; w < 2; ++w)
      std::cout << (s == 0 ? "shaped" : "naive ") << " "
                << (w == 0 ? "default wheels" : "ideal wheels  ") << ": " << totals[s][w][1] << "/"
                << totals[s][w][0]
                << " runs within tolerance (at the end and settled); misses: " << totals[s][w][2]
                << " from the per-run wheel error, " << totals[s][w][3] << " from shaping\n";
  // The per-run systematic error the open-loop command cannot see (simulator: each wheel radius
  // and the track scaled by 1 + N(0, stddev)). A turn scales by (r_l + r_r) / 2r / (T / T0),
  // a move by (r_l + r_r) / 2r, to first order.
  const double sr = base.odometry.wheel_radius_error_stddev;
  const double st = base.odometry.track_width_error_stddev;
  const double sigma_turn = std::sqrt(st * st + sr * sr / 2.0), sigma_move = sr / std::sqrt(2.0);
  auto beyond = [](double sigma) {
    return sigma > 0 ? std::erfc(0.01 / (sigma * std::sqrt(2.0))) : 0.0;
  };
  std::cout << "per-run wheel error (odometry.*_error_stddev): turn scale sigma "
            << fmt(100 * sigma_turn, "%.2f") << "% (beyond 1% in "
            << fmt(100 * beyond(sigma_turn), "%.1f") << "% of runs), move scale sigma "
            << fmt(100 * sigma_move, "%.2f") << "% (beyond 1% in "
            << fmt(100 * beyond(sigma_move), "%.2g") << "%); largest seen here: turn "
            << fmt(max_scale_pct[0], "%.2f") << "%, move " << fmt(max_scale_pct[1], "%.2f")
            << "%\n";
  out.writeText("control_runs.csv", runs_csv.str());
  out.writeText("control_summary.csv", summary.str());
  BarChart chart;
  chart.title = "eval control: max |error| at the command's end / tolerance (1% or 1 deg / 2 cm)";
  chart.y_label = "error / tolerance (log)";
  chart.log_scale = true;
  chart.reference_line = 1.0;
  ChartSeries series[4] = {{"shaped, default wheels", {}},
                           {"shaped, ideal wheels", {}},
                           {"naive, default wheels", {}},
                           {"naive, ideal wheels", {}}};
  for (const TimedCommand& c : grid) {
    const bool is_turn = c.kind == TimedCommandKind::kTurn;
    chart.categories.push_back(std::string(is_turn ? "turn " : "move ") + fmt(c.amount) +
                               (is_turn ? " deg " : " m ") + fmt(c.duration_s) + " s");
    for (const Row& r : rows) {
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
  if (!o.quiet) std::cerr << "eval control: outputs in " << o.out_dir << "/\n";
  return 0;
}

}  // namespace

Subcommand addEvalControlCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand("control", "Open-loop control accuracy (journal A2)");
  auto options = std::make_shared<EvalControlOptions>();
  EvalControlOptions& o = *options;
  cmd->add_option("--angles", o.angles_deg, "Turns (deg, CCW positive)")->capture_default_str();
  cmd->add_option("--turn-durations", o.turn_durations_s, "Turn durations (s)")
      ->capture_default_str();
  cmd->add_option("--distances", o.distances_m, "Moves (m)")->capture_default_str();
  cmd->add_option("--move-durations", o.move_durations_s, "Move durations (s)")
      ->capture_default_str();
  cmd->add_option("--seeds", o.seeds,
                  "Seeds per request with the default config (each its own wheel errors)")
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "First seed")->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "Totals only");
  return {cmd, [options] { return runEvalControl(*options); }};
}

}  // namespace marblebot::app
