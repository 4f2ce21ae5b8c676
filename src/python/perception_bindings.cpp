// marblebot.detect_marbles and marblebot.localize_log: the vision and localization modules on
// their own, on a numpy image and on a recorded CARMEN log.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fstream>

#include "env_core.h"
#include "marblebot/core/error.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/localization/log_replay.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot::python {
namespace {

py::dict detectionDict(const MarbleDetection& d) {
  py::dict out;
  out["range_m"] = d.range_m;
  out["bearing_rad"] = d.bearing_rad;
  out["elevation_rad"] = d.elevation_rad;
  out["centre_px"] = py::make_tuple(d.centre_u_px, d.centre_v_px);
  out["radius_px"] = d.radius_px;
  out["position_robot_m"] =
      py::make_tuple(d.position_robot[0], d.position_robot[1], d.position_robot[2]);
  out["colour_fraction"] = d.colour_fraction;
  return out;
}

// An H x W x 3 uint8 image (RGB unless bgr) -> detections of the configured camera.
py::dict detectMarbles(const py::array& image, const std::string& config_path,
                       const std::vector<std::string>& overrides, bool bgr) {
  const Config config = loadConfig(config_path, overrides);
  if (image.dtype().kind() != 'u' || image.itemsize() != 1 || image.ndim() != 3 ||
      image.shape(2) != 3)
    throw InputError("image: expected an H x W x 3 uint8 array, got dtype " +
                     py::str(image.dtype()).cast<std::string>() + " and shape " +
                     py::str(py::tuple(image.attr("shape"))).cast<std::string>());
  const int height = static_cast<int>(image.shape(0)), width = static_cast<int>(image.shape(1));
  // A contiguous BGR copy (the detector's layout), whatever the input's strides.
  auto pixels = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
  std::vector<std::uint8_t> frame(pixels.data(), pixels.data() + pixels.size());
  if (!bgr)
    for (std::size_t p = 0; p + 2 < frame.size(); p += 3) std::swap(frame[p], frame[p + 2]);
  const MarbleDetector detector(config.camera, config.vision);
  DetectionResult result;
  {
    py::gil_scoped_release release;
    result = detector.detect({frame.data(), width, height});
  }
  py::dict out;
  out["status"] = toString(result.status);
  py::list marbles;
  for (const MarbleDetection& d : result.marbles) marbles.append(detectionDict(d));
  out["marbles"] = marbles;
  out["hough_candidates"] = result.hough_candidates;
  out["edge_pixels"] = result.edge_pixels;
  return out;
}

// The particle filter along a CARMEN log: odometry and scan of each record in turn.
py::dict localizeLog(const std::string& map_path, const std::string& log_path,
                     const std::string& config_path, const std::vector<std::string>& overrides,
                     const std::optional<std::vector<double>>& start, std::uint64_t seed) {
  const Config config = loadConfig(config_path, overrides);
  const LoadedMap map = loadMap(map_path, {config.map.resolution_m, config.map.negate,
                                           config.map.occupied_thresh, config.map.free_thresh});
  std::ifstream in(log_path);
  if (!in) throw InputError(log_path + ": cannot open the CARMEN log");
  const std::vector<CarmenScanRecord> records = readCarmenLog(in, log_path);
  std::optional<Pose2> initial;
  if (start) {
    const std::vector<double>& s = *start;
    if (s.size() != 3) throw InputError("start: expected (x, y, theta) in m, m, rad");
    initial = Pose2{s[0], s[1], s[2]};
  }
  LogReplay replay;
  {
    py::gil_scoped_release release;
    replay = replayLog(map.grid, config.localization, records, initial, seed);
  }
  const auto n = static_cast<py::ssize_t>(records.size());
  py::array_t<double> t(n), estimate({n, py::ssize_t{3}}), odometry({n, py::ssize_t{3}});
  std::vector<std::string> status(records.size());
  for (std::size_t i = 0; i < replay.steps.size(); ++i) {
    const LogReplayStep& step = replay.steps[i];
    double* row = estimate.mutable_data(static_cast<py::ssize_t>(i), 0);
    row[0] = step.estimate.x, row[1] = step.estimate.y, row[2] = step.estimate.theta;
    row = odometry.mutable_data(static_cast<py::ssize_t>(i), 0);
    row[0] = step.odometry.x, row[1] = step.odometry.y, row[2] = step.odometry.theta;
    *t.mutable_data(static_cast<py::ssize_t>(i)) = step.t_s;
    status[i] = toString(step.status);
  }
  py::dict out;
  out["t_s"] = t;
  out["estimate"] = estimate;
  out["odometry"] = odometry;
  out["status"] = status;
  out["scans"] = records.size();
  out["updates"] = replay.summary.updates;
  return out;
}

}  // namespace

void bindDetection(py::module_& m) {
  m.def("detect_marbles", &detectMarbles, py::arg("image"), py::arg("config_path"),
        py::arg("overrides"), py::arg("bgr") = false,
        "Marble detections in one camera frame (H x W x 3 uint8)");
}

void bindLocalization(py::module_& m) {
  m.def("localize_log", &localizeLog, py::arg("map_path"), py::arg("log_path"),
        py::arg("config_path"), py::arg("overrides"), py::arg("start"), py::arg("seed"),
        "The particle filter along a CARMEN log: estimate per scan");
}

}  // namespace marblebot::python
