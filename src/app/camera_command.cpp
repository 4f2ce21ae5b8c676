// `marblebot camera`: renders one camera frame from a given robot pose with exactly the marbles
// given (frame.png) and writes where OpenCV's cv::projectPoints puts each marble's centre with
// the same K and distortion (projections.json).
#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "marblebot/core/config.h"
#include "marblebot/core/error.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/sim/camera.h"
#include "marblebot/vision/marble_detector.h"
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
  const CameraRenderer renderer(map.grid, config.camera, config.marbles.radius_m);
  RandomStream noise(o.seed, "camera");
  const CameraImage image = renderer.render(pose, marbles, &noise);

  std::vector<std::array<double, 3>> centres;
  for (const Point2& m : marbles) centres.push_back({m.x, m.y, config.marbles.radius_m});
  const std::vector<ProjectedPoint> projected = projectWorldPoints(config.camera, pose, centres);
  std::array<double, 9> rotation{};
  std::array<double, 3> position{};
  cameraExtrinsics(config.camera, pose, rotation, position);

  const CameraConfig& c = config.camera;
  const double f = focalLengthPx(c);
  nlohmann::ordered_json json;
  json["camera"] = {{"fx", f},
                    {"fy", f},
                    {"cx", c.cx_px},
                    {"cy", c.cy_px},
                    {"dist", {c.k1, c.k2, c.p1, c.p2, c.k3}},
                    {"width", c.width_px},
                    {"height", c.height_px},
                    {"position", {position[0], position[1], position[2]}},
                    {"yaw", pose.theta},
                    {"pitch", c.pitch_rad}};
  json["marble_radius_m"] = config.marbles.radius_m;
  json["pixel_convention"] = "pixel centres at integer coordinates (OpenCV)";
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < marbles.size(); ++i) {
    nlohmann::ordered_json m;
    m["position"] = {centres[i][0], centres[i][1], centres[i][2]};
    if (projected[i].in_front)
      m["centre_px"] = {projected[i].u_px, projected[i].v_px};
    else
      m["centre_px"] = nullptr;
    m["in_view"] = projected[i].in_view;
    list.push_back(m);
  }
  json["marbles"] = list;

  const OutputDirectory out(o.out_dir, {"projections.json", "frame.png"});
  const std::string temporary = out.temporaryPath("frame.png");
  writeCameraImagePng(image, temporary);
  out.commit("frame.png");
  out.writeText("projections.json", json.dump(2) + "\n");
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
