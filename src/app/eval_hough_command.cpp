// `marblebot eval hough` and `marblebot eval distance`: journals A4 (detection) and A5
// (distance) redone; the experiment is eval/hough_experiment.h. The table goes to stdout,
// <name>.csv and <name>.png to --out.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/hough_experiment.h"
#include "marblebot/eval/interruption.h"
#include "marblebot/report/output_directory.h"
#include "stop_signal.h"
#include "subcommand.h"

namespace marblebot::app {

// Shared by eval_distance_command.cpp (declared there).
Subcommand addMarbleVisionEval(CLI::App& eval, const std::string& name,
                               const std::string& description);

namespace {

struct MarbleEvalOptions {
  std::string name;  // hough | distance: the file stem and the chart's view
  eval::HoughExperimentOptions experiment;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir;
};

int runMarbleEval(MarbleEvalOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  o.experiment.validate();
  o.experiment.stop_requested = installStopHandlers();
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  OutputDirectory out(o.out_dir, withStatus(eval::houghOutputFiles(o.name)));
  const eval::HoughResults results = eval::runHoughExperiment(config, o.experiment);
  eval::writeHoughOutputs(results, o.experiment, o.name, out);
  eval::writeStatus(out, "eval " + o.name, results.completed, o.experiment.runs);
  out.publish();
  if (o.experiment.realistic())
    std::cout << "world realistic: distractors " << config.world.distractor_red_objects
              << " red boxes and cylinders + " << config.world.distractor_spheres
              << " spheres per frame, camera effects (noise " << config.world.camera_noise_stddev
              << ", gain " << config.world.camera_gain_stddev << ", offset "
              << config.world.camera_offset_stddev << ", blur "
              << config.world.camera_blur_px_per_rad_s << " px per rad/s)\n";
  std::cout << eval::houghTableText(eval::houghRows(results, o.experiment));
  return results.completed ? 0 : 1;
}

}  // namespace

Subcommand addMarbleVisionEval(CLI::App& eval, const std::string& name,
                               const std::string& description) {
  CLI::App* cmd = eval.add_subcommand(name, description);
  auto options = std::make_shared<MarbleEvalOptions>();
  MarbleEvalOptions& o = *options;
  eval::HoughExperimentOptions& e = o.experiment;
  o.name = name;
  o.out_dir = "out-eval-" + name;
  cmd->add_option("--runs", e.runs, "Seeds (runs)")->capture_default_str();
  cmd->add_option("--trials", e.trials, "Frames per run and noise level")->capture_default_str();
  cmd->add_option("--noise", e.noise, "Pixel noise of the noisy condition (grey levels)")
      ->capture_default_str();
  cmd->add_option("--min-range", e.min_range_m, "Nearest marble (m)")->capture_default_str();
  cmd->add_option("--max-range", e.max_range_m, "Farthest marble (m)")->capture_default_str();
  cmd->add_option("--bin", e.bin_m, "Distance bin width (m)")->capture_default_str();
  cmd->add_option("--seed", e.seed, "First seed")->capture_default_str();
  cmd->add_option("--world", e.world,
                  "clean, or realistic: the world's distractors and camera effects (issue #19)")
      ->capture_default_str();
  cmd->add_option("--max-turn-rate", e.max_turn_rate_rad_s,
                  "Realistic: turn rate during a frame, uniform in +- this (rad/s; motion blur)")
      ->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  return {cmd, [options] { return runMarbleEval(*options); }};
}

Subcommand addEvalHoughCommand(CLI::App& eval) {
  return addMarbleVisionEval(eval, "hough", "Marble detection by distance (journal A4)");
}

}  // namespace marblebot::app
