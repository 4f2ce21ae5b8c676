// marblebot._marblebot.EnvCore: one AgentEnv behind marblebot.Env (env.py holds the Gymnasium
// surface: spaces, render, the docstrings users read).
#include <pybind11/stl.h>

#include <mutex>

#include "env_core.h"
#include "marblebot/core/error.h"

namespace marblebot::python {
namespace {

// One step or reset at a time per env: a second Python thread gets a RuntimeError, not a race.
class BusyGuard {
 public:
  explicit BusyGuard(std::mutex& mutex) : lock_(mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) throw RunError("the env is being stepped by another thread");
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

class EnvCore {
 public:
  EnvCore(const EnvArgs& args, std::optional<std::uint64_t> seed)
      : world_(makeWorld(args)),
        env_(world_.spec),
        seeds_(seed.value_or(world_.spec.config.sim.seed)) {}

  py::tuple reset(std::optional<std::uint64_t> seed) {
    BusyGuard busy(mutex_);
    const std::uint64_t s = seeds_.next(seed);
    {
      py::gil_scoped_release release;
      env_.reset(s);
    }
    return py::make_tuple(observation(), infoOf(env_, {}, world_.truth_in_info));
  }

  py::tuple step(const py::handle& action) {
    BusyGuard busy(mutex_);
    const std::array<double, 2> a = actionFrom(action);
    AgentStepResult r;
    {
      py::gil_scoped_release release;
      r = env_.step(a);
    }
    return py::make_tuple(observation(), r.reward, r.terminated, r.truncated,
                          infoOf(env_, r, world_.truth_in_info));
  }

  py::dict observation() const {
    ObservationArrays obs(env_, 0);
    env_.observe(obs.row(0));
    return obs.dict();
  }

  /// The last camera frame (H x W x 3 RGB), or None without a camera or before reset.
  py::object cameraFrame() const {
    if (!env_.hasCamera() || !env_.started()) return py::none();
    py::array_t<std::uint8_t> rgb({env_.cameraHeight(), env_.cameraWidth(), 3});
    ObservationBuffers b;
    b.camera = rgb.mutable_data();
    env_.observe(b);
    return rgb;
  }

  /// Wall seconds per phase since the last reset: the simulator's (motor, physics, lidar,
  /// odometry) and the robot stack's (localize, camera render, vision, decide).
  py::dict profile() const {
    py::dict out;
    if (!env_.started()) return out;
    const SimulatorProfile& sim = env_.episode()->simulator().profile();
    const EpisodeProfile& episode = env_.episode()->profile();
    out["motor_s"] = sim.motor_s;
    out["physics_s"] = sim.physics_s;
    out["lidar_s"] = sim.lidar_s;
    out["odometry_s"] = sim.odometry_s;
    out["localize_s"] = episode.localize_s;
    out["camera_render_s"] = episode.camera_render_s;
    out["vision_s"] = episode.vision_s;
    out["decide_s"] = episode.decide_s;
    out["ticks"] = sim.ticks;
    return out;
  }

  py::object truth() const {
    if (!env_.started()) return py::none();
    return truthOf(env_);
  }

  const AgentEnv& env() const { return env_; }
  const EnvWorld& world() const { return world_; }

 private:
  EnvWorld world_;
  AgentEnv env_;
  SeedSequence seeds_;
  std::mutex mutex_;
};

// The grid as an image: 254 free, 0 occupied, 205 unknown (map_server's trinary PNG).
py::array_t<std::uint8_t> mapImage(const OccupancyGrid& grid) {
  py::array_t<std::uint8_t> image({grid.rows(), grid.cols()});
  std::uint8_t* out = image.mutable_data();
  const std::vector<CellState>& cells = grid.cells();
  for (std::size_t i = 0; i < cells.size(); ++i)
    out[i] = cells[i] == CellState::kFree ? 254 : cells[i] == CellState::kOccupied ? 0 : 205;
  return image;
}

void bindEnvArgs(py::module_& m) {
  py::class_<EnvArgs>(m, "EnvArgs", "What an Env or VectorEnv is made from (see marblebot.Env)")
      .def(py::init<>())
      .def_readwrite("map_path", &EnvArgs::map_path)
      .def_readwrite("config_path", &EnvArgs::config_path)
      .def_readwrite("overrides", &EnvArgs::overrides)
      .def_readwrite("start", &EnvArgs::start)
      .def_readwrite("action", &EnvArgs::action)
      .def_readwrite("localization", &EnvArgs::localization)
      .def_readwrite("camera", &EnvArgs::camera)
      .def_readwrite("detections", &EnvArgs::detections)
      .def_readwrite("truth_in_info", &EnvArgs::truth_in_info);
}

}  // namespace

void bindEnv(py::module_& m) {
  bindEnvArgs(m);
  py::class_<EnvCore>(m, "EnvCore", "The C++ environment behind marblebot.Env")
      .def(py::init<const EnvArgs&, std::optional<std::uint64_t>>(), py::arg("args"),
           py::arg("seed") = py::none())
      .def("reset", &EnvCore::reset, py::arg("seed") = py::none(),
           "New episode (seed: None continues the env's sequence) -> (obs, info)")
      .def("step", &EnvCore::step, py::arg("action"),
           "Holds the action for one decision period -> (obs, reward, terminated, truncated, "
           "info)")
      .def("observation", &EnvCore::observation, "The current observation (fresh arrays)")
      .def("camera_frame", &EnvCore::cameraFrame, "The last camera frame, RGB, or None")
      .def("profile", &EnvCore::profile, "Wall seconds per phase since the last reset")
      .def("truth", &EnvCore::truth, "Ground truth (evaluation): {'pose', 'marbles'} or None")
      .def_property_readonly("beams", [](const EnvCore& e) { return e.env().beams(); })
      .def_property_readonly(
          "range_max_m", [](const EnvCore& e) { return e.env().spec().config.lidar.range_max_m; })
      .def_property_readonly("action_low", [](const EnvCore& e) { return e.env().actionLow(); })
      .def_property_readonly("action_high", [](const EnvCore& e) { return e.env().actionHigh(); })
      .def_property_readonly("has_camera", [](const EnvCore& e) { return e.env().hasCamera(); })
      .def_property_readonly("has_detections",
                             [](const EnvCore& e) { return e.env().spec().detections; })
      .def_property_readonly("has_estimate",
                             [](const EnvCore& e) {
                               return e.env().spec().localization ==
                                      LocalizationMode::kParticleFilter;
                             })
      .def_property_readonly("camera_shape",
                             [](const EnvCore& e) {
                               return py::make_tuple(e.env().cameraHeight(), e.env().cameraWidth(),
                                                     3);
                             })
      .def_property_readonly("max_detections",
                             [](const EnvCore& e) { return e.env().maxDetections(); })
      .def_property_readonly("ticks_per_step",
                             [](const EnvCore& e) { return e.env().ticksPerStep(); })
      .def_property_readonly("dt_s",
                             [](const EnvCore& e) { return e.env().spec().config.sim.dt_s; })
      .def_property_readonly("done", [](const EnvCore& e) { return e.env().done(); })
      .def_property_readonly("start",
                             [](const EnvCore& e) {
                               const Pose2& s = e.env().spec().start;
                               return py::make_tuple(s.x, s.y, s.theta);
                             })
      .def_property_readonly("map_image",
                             [](const EnvCore& e) { return mapImage(e.world().map->grid); })
      .def_property_readonly("map_resolution_m",
                             [](const EnvCore& e) { return e.world().map->grid.resolution(); })
      .def_property_readonly("map_origin",
                             [](const EnvCore& e) {
                               const Point2 o = e.world().map->grid.origin();
                               return py::make_tuple(o.x, o.y);
                             })
      .def_property_readonly("marble_radius_m", [](const EnvCore& e) {
        return e.env().spec().config.marbles.radius_m;
      });
}

}  // namespace marblebot::python
