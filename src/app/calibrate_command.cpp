// `marblebot calibrate`: calibrate the camera from rendered checkerboard views with Ceres and
// with OpenCV, against the true values (eval/calibration_experiment.h). Table on stdout,
// calibration.csv and board.png (the first view) in --out.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/calibration_experiment.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct CalibrateOptions {
  eval::CalibrationExperimentOptions experiment;
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out/calibrate";
};

int runCalibrate(const CalibrateOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  o.experiment.validate();
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  OutputDirectory out(o.out_dir, eval::calibrationOutputFiles());
  const eval::CalibrationExperimentResult result =
      eval::runCalibrationExperiment(config, o.experiment);
  eval::writeCalibrationOutputs(result, out);
  out.publish();
  std::cout << eval::calibrationTableText(result);
  return 0;
}

}  // namespace

Subcommand addCalibrateCommand(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Calibrate the camera from rendered checkerboards");
  auto options = std::make_shared<CalibrateOptions>();
  CalibrateOptions& o = *options;
  eval::CalibrationExperimentOptions& e = o.experiment;
  cmd->add_option("--views", e.views, "Views of the board found and used (>= 15 advised)")
      ->capture_default_str();
  cmd->add_option("--cols", e.inner_cols, "Inner corners per row")->capture_default_str();
  cmd->add_option("--rows", e.inner_rows, "Inner corners per column")->capture_default_str();
  cmd->add_option("--square", e.square_m, "Square size (m)")->capture_default_str();
  cmd->add_option("--supersample", e.supersample,
                  "Sub-pixels per pixel side averaged per pixel (1 = one sample per pixel)")
      ->capture_default_str();
  cmd->add_option("--seed", e.seed, "Seed of the views and pixel noise")->capture_default_str();
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  return {cmd, [options] { return runCalibrate(*options); }};
}

}  // namespace marblebot::app
