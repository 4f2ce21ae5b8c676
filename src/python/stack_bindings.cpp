// The robot stack from Python (marblebot.run, plan_rooms, detect_marbles, localize_log,
// qlearn, MarbleGame) and the determinism reference (reference_rollout). Each is a thin call
// into the module libraries; marblebot/__init__.py holds the keyword-argument surface.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "env_core.h"
#include "marblebot/core/error.h"
#include "marblebot/eval/qlearn_experiment.h"
#include "marblebot/eval/rooms_plan.h"
#include "marblebot/learning/marble_game.h"
#include "marblebot/learning/q_learning.h"
#include "marblebot/localization/carmen_log.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/runner/agent_env_reference.h"
#include "marblebot/runner/run.h"
#include "marblebot/vision/marble_detector.h"

namespace marblebot::python {
namespace {

/// marblebot.run's options, as the run command's flags name them.
struct RunArgs {
  std::string config_path, map_path, out_dir, data_dir, carmen_log;
  std::vector<std::string> overrides;
  std::optional<std::vector<double>> start;
  std::string localization = "pf", route = "tsp", planner = "ompl";
  bool avoidance = true, vision = true, collect = true, video = false;
};

LoadedMap loadMapFor(const std::string& path, const Config& c) {
  return loadMap(path,
                 {c.map.resolution_m, c.map.negate, c.map.occupied_thresh, c.map.free_thresh});
}

std::optional<Pose2> poseFrom(const std::optional<std::vector<double>>& values) {
  if (!values) return std::nullopt;
  if (values->size() != 2 && values->size() != 3)
    throw InputError("start: expected (x, y) or (x, y, theta) in m, m, rad");
  const std::vector<double>& s = *values;
  return Pose2{s[0], s[1], s.size() == 3 ? normalizeAngle(s[2]) : 0.0};
}

LocalizationMode localizationFrom(const std::string& text) {
  if (text == "pf") return LocalizationMode::kParticleFilter;
  if (text == "odom") return LocalizationMode::kOdometry;
  if (text == "truth") return LocalizationMode::kTruth;
  throw InputError("localization '" + text + "': expected 'pf', 'odom' or 'truth'");
}

// The mission, as `marblebot run` would run it with these flags; summary.json's text.
std::string runMissionJson(const RunArgs& a) {
  RunRequest request;
  request.config = loadConfig(a.config_path, a.overrides);
  const LoadedMap map = loadMapFor(a.map_path, request.config);
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, request.config.robot.radius_m);
  request.start = chooseStartPose(poseFrom(a.start), map, field, request.config.robot.radius_m);
  request.map = &map;
  request.field = &field;
  request.out_dir = a.out_dir;
  request.localization = localizationFrom(a.localization);
  request.carmen_log_path = a.carmen_log;
  request.behaviour.mission = a.route != "none";
  if (request.behaviour.mission) request.behaviour.options.route = parseRouteMode(a.route);
  if (a.planner != "ompl" && a.planner != "straight")
    throw InputError("planner '" + a.planner + "': expected 'ompl' or 'straight'");
  request.behaviour.options.ompl = a.planner == "ompl";
  request.behaviour.options.avoidance = a.avoidance;
  request.behaviour.options.vision = a.vision;
  request.behaviour.options.collect = a.collect;
  std::string& rules = request.config.avoidance.rules_file;
  if (!std::filesystem::path(rules).is_absolute() && !std::filesystem::exists(rules))
    rules = (std::filesystem::path(a.data_dir) / rules).string();
  if (a.video) request.video_path = "video.mp4";
  auto on_off = [](bool on) { return std::string(on ? "on" : "off"); };
  request.modules = {{"localization", a.localization},
                     {"route", a.route},
                     {"planner", a.planner},
                     {"avoidance", a.avoidance ? "fuzzy" : "off"},
                     {"vision", on_off(a.vision)},
                     {"collect", on_off(a.collect)},
                     {"behaviour", request.behaviour.mission ? "mission" : "wander (no route)"}};
  py::gil_scoped_release release;
  // One mission at a time per process: fuzzylite's factory and OMPL's seed are process-wide
  // (DEPENDENCIES.md; planning/path_planner.h), so concurrent runs from Python threads wait.
  static std::mutex one_mission;
  const std::lock_guard<std::mutex> lock(one_mission);
  return summaryJson(runMission(request).summary);
}

std::string planRoomsJson(const std::string& map_path, const std::string& config_path,
                          const std::vector<std::string>& overrides,
                          const std::optional<std::vector<double>>& start, const std::string& route,
                          const std::string& planner) {
  const Config config = loadConfig(config_path, overrides);
  const LoadedMap map = loadMapFor(map_path, config);
  const RouteStrategy strategy = parseRouteStrategy(route, "route");
  const PlannerKind kind = parsePlannerKind(planner, "planner");
  py::gil_scoped_release release;
  const eval::RoomsPlan plan = eval::planRooms(map, config, poseFrom(start), strategy, kind);
  return eval::roomsJson(map_path, plan, planner);
}

void bindRunAndRooms(py::module_& m) {
  py::class_<RunArgs>(m, "RunArgs", "marblebot.run's options (see marblebot.run)")
      .def(py::init<>())
      .def_readwrite("config_path", &RunArgs::config_path)
      .def_readwrite("map_path", &RunArgs::map_path)
      .def_readwrite("out_dir", &RunArgs::out_dir)
      .def_readwrite("data_dir", &RunArgs::data_dir)
      .def_readwrite("carmen_log", &RunArgs::carmen_log)
      .def_readwrite("overrides", &RunArgs::overrides)
      .def_readwrite("start", &RunArgs::start)
      .def_readwrite("localization", &RunArgs::localization)
      .def_readwrite("route", &RunArgs::route)
      .def_readwrite("planner", &RunArgs::planner)
      .def_readwrite("avoidance", &RunArgs::avoidance)
      .def_readwrite("vision", &RunArgs::vision)
      .def_readwrite("collect", &RunArgs::collect)
      .def_readwrite("video", &RunArgs::video);
  m.def("run_mission_json", &runMissionJson, py::arg("args"),
        "Runs the mission and writes its outputs into args.out_dir; summary.json's text");
  m.def("plan_rooms_json", &planRoomsJson, py::arg("map_path"), py::arg("config_path"),
        py::arg("overrides"), py::arg("start"), py::arg("route"), py::arg("planner"),
        "Rooms, nodes, coverage, route and legs of a map (rooms.json's text)");
}

}  // namespace

void bindDetection(py::module_& m);
void bindLocalization(py::module_& m);
void bindLearning(py::module_& m);

void bindStack(py::module_& m) {
  bindRunAndRooms(m);
  bindDetection(m);
  bindLocalization(m);
  bindLearning(m);
  m.def(
      "reference_rollout",
      [](const EnvArgs& args, std::uint64_t seed, const py::array_t<double>& commands) {
        const EnvWorld world = makeWorld(args);
        if (commands.ndim() != 2 || commands.shape(1) != 2)
          throw InputError("commands: expected shape (T, 2)");
        std::vector<VelocityCommand> c;
        for (py::ssize_t k = 0; k < commands.shape(0); ++k)
          c.push_back({commands.at(k, 0), commands.at(k, 1)});
        ReferenceRollout r;
        {
          py::gil_scoped_release release;
          r = referenceRollout(world.map->grid, world.spec.config, world.spec.start, seed, c);
        }
        const auto steps = static_cast<py::ssize_t>(r.lidar.size());
        const auto beams = static_cast<py::ssize_t>(world.spec.config.lidar.beams);
        py::array_t<float> lidar({steps, beams});
        py::array_t<double> odometry({steps, py::ssize_t{3}});
        for (py::ssize_t k = 0; k < steps; ++k) {
          for (py::ssize_t i = 0; i < beams; ++i) lidar.mutable_at(k, i) = r.lidar[k][i];
          odometry.mutable_at(k, 0) = r.odometry[k].x;
          odometry.mutable_at(k, 1) = r.odometry[k].y;
          odometry.mutable_at(k, 2) = r.odometry[k].theta;
        }
        py::dict out;
        out["lidar"] = lidar;
        out["odometry"] = odometry;
        out["marbles_collected"] = r.marbles_collected;
        return out;
      },
      py::arg("args"), py::arg("seed"), py::arg("commands"),
      "The commands played through a plain Episode (runner/agent_env_reference.h): the "
      "observations Env must reproduce");
}

}  // namespace marblebot::python
