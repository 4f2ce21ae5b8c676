// `marblebot eval control`: journal A2 redone (issue #4); the experiment is
// eval/control_experiment.h. Table on stdout, control_runs.csv, control_summary.csv, control.png.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/control_experiment.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/report/output_directory.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct EvalControlOptions {
  eval::ControlExperimentOptions experiment;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out-eval-control";
  bool quiet = false;
};

int runEvalControl(EvalControlOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  o.experiment.validate();
  o.experiment.stop_requested = installStopHandlers();
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  OutputDirectory out(o.out_dir, withStatus(eval::controlOutputFiles()));
  const eval::ControlResults results = eval::runControlExperiment(config, o.experiment);
  std::cout << eval::controlTableText(results, !o.quiet)
            << eval::controlTotalsText(results, config);
  eval::writeControlOutputs(results, out);
  eval::writeStatus(out, "eval control", results.completed, static_cast<long>(results.rows.size()));
  out.publish();
  if (!o.quiet) std::cerr << "eval control: outputs in " << o.out_dir << "/\n";
  return results.completed ? 0 : 1;
}

}  // namespace

Subcommand addEvalControlCommand(CLI::App& eval) {
  CLI::App* cmd = eval.add_subcommand("control", "Open-loop control accuracy (journal A2)");
  auto options = std::make_shared<EvalControlOptions>();
  EvalControlOptions& o = *options;
  eval::ControlExperimentOptions& e = o.experiment;
  cmd->add_option("--angles", e.angles_deg, "Turns (deg, CCW positive)")->capture_default_str();
  cmd->add_option("--turn-durations", e.turn_durations_s, "Turn durations (s)")
      ->capture_default_str();
  cmd->add_option("--distances", e.distances_m, "Moves (m)")->capture_default_str();
  cmd->add_option("--move-durations", e.move_durations_s, "Move durations (s)")
      ->capture_default_str();
  cmd->add_option("--seeds", e.seeds,
                  "Seeds per request with the default config (each its own wheel errors)")
      ->capture_default_str();
  cmd->add_option("--seed", e.seed, "First seed")->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "Totals only");
  return {cmd, [options] { return runEvalControl(*options); }};
}

}  // namespace marblebot::app
