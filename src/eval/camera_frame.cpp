#include "marblebot/eval/camera_frame.h"

#include <nlohmann/json.hpp>

#include "marblebot/core/random.h"

namespace marblebot::eval {

CameraFrame renderCameraFrame(const OccupancyGrid& grid, const Config& config, const Pose2& pose,
                              const std::vector<Point2>& marbles, std::uint64_t seed) {
  const CameraRenderer renderer(grid, config.camera, config.marbles.radius_m);
  RandomStream noise(seed, "camera");
  CameraFrame frame;
  frame.pose = pose;
  frame.image = renderer.render(pose, marbles, &noise);
  for (const Point2& m : marbles) frame.centres.push_back({m.x, m.y, config.marbles.radius_m});
  frame.projected = projectWorldPoints(config.camera, pose, frame.centres);
  std::array<double, 9> rotation{};
  cameraExtrinsics(config.camera, pose, rotation, frame.camera_position);
  return frame;
}

std::string projectionsJson(const CameraFrame& frame, const Config& config) {
  const CameraConfig& c = config.camera;
  const double f = focalLengthPx(c);
  const std::array<double, 3>& position = frame.camera_position;
  nlohmann::ordered_json json;
  json["camera"] = {{"fx", f},
                    {"fy", f},
                    {"cx", c.cx_px},
                    {"cy", c.cy_px},
                    {"dist", {c.k1, c.k2, c.p1, c.p2, c.k3}},
                    {"width", c.width_px},
                    {"height", c.height_px},
                    {"position", {position[0], position[1], position[2]}},
                    {"yaw", frame.pose.theta},
                    {"pitch", c.pitch_rad}};
  json["marble_radius_m"] = config.marbles.radius_m;
  json["pixel_convention"] = "pixel centres at integer coordinates (OpenCV)";
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < frame.centres.size(); ++i) {
    const ProjectedPoint& p = frame.projected[i];
    nlohmann::ordered_json m;
    m["position"] = {frame.centres[i][0], frame.centres[i][1], frame.centres[i][2]};
    if (p.in_front)
      m["centre_px"] = {p.u_px, p.v_px};
    else
      m["centre_px"] = nullptr;
    m["in_view"] = p.in_view;
    list.push_back(m);
  }
  json["marbles"] = list;
  return json.dump(2) + "\n";
}

std::vector<std::string> cameraFrameOutputFiles() {
  return {"projections.json", "frame.png"};
}

void writeCameraFrameOutputs(const CameraFrame& frame, const Config& config,
                             const OutputDirectory& out) {
  writeCameraImagePng(frame.image, out.temporaryPath("frame.png"));
  out.commit("frame.png");
  out.writeText("projections.json", projectionsJson(frame, config));
}

}  // namespace marblebot::eval
