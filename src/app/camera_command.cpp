// `marblebot camera`: renders one camera frame from a given robot pose with exactly the marbles
// given (frame.png) and writes where OpenCV's cv::projectPoints puts each marble's centre with
// the same K and distortion (projections.json); eval/camera_frame.h.
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/camera_frame.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct CameraOptions {
  std::string config_path;
  std::string map_path = "maps/bigworld.yaml";
  std::string pose;
  std::vector<std::string> marbles;
  std::vector<std::string> overrides;
  std::string out_dir = "out/camera";
  std::uint64_t seed = 1;
};

int runCamera(const CameraOptions& o) {
  if (o.out_dir.empty()) throw InputError("--out '': expected a folder path");
  if (o.pose.empty()) throw InputError("--pose: required, x,y,theta (m, m, rad)");
  const Config config = loadConfig(resolveDataPath(o.config_path), o.overrides);
  const Pose2 pose = parsePose(o.pose, "--pose");
  std::vector<Point2> marbles;
  for (const std::string& text : o.marbles) {
    const Pose2 p = parsePose(text, "--marble");
    marbles.push_back({p.x, p.y});
  }
  const LoadedMap map = loadMapForConfig(o.map_path, config);
  OutputDirectory out(o.out_dir, eval::cameraFrameOutputFiles());
  const eval::CameraFrame frame = eval::renderCameraFrame(map.grid, config, pose, marbles, o.seed);
  eval::writeCameraFrameOutputs(frame, config, out);
  out.publish();
  return 0;
}

}  // namespace

Subcommand addCameraCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("camera", "Render one camera frame with marble projections");
  auto options = std::make_shared<CameraOptions>();
  CameraOptions& o = *options;
  cmd->add_option("--config", o.config_path, "YAML config over the built-in defaults");
  cmd->add_option("--map", o.map_path, "Map: ROS map_server YAML or PNG")->capture_default_str();
  cmd->add_option("--pose", o.pose, "Robot pose x,y,theta (m, m, rad)")->required();
  cmd->add_option("--marble", o.marbles, "Marble centre on the floor x,y (m), repeatable");
  cmd->add_option("--seed", o.seed, "Seed of the pixel noise (camera.noise_stddev)");
  cmd->add_option("--out", o.out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--set", o.overrides, "Any config value: section.key=value (repeatable)");
  return {cmd, [options] { return runCamera(*options); }};
}

}  // namespace marblebot::app
