#include "env_core.h"

#include <cmath>
#include <string>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/runner/run.h"

namespace marblebot::python {
namespace {

ActionKind parseAction(const std::string& text) {
  if (text == "velocity") return ActionKind::kVelocity;
  if (text == "wheels") return ActionKind::kWheelSpeeds;
  throw InputError("action '" + text + "': expected 'velocity' (speed, turn rate) or 'wheels'");
}

LocalizationMode parseLocalization(const std::string& text) {
  if (text == "odom") return LocalizationMode::kOdometry;
  if (text == "pf") return LocalizationMode::kParticleFilter;
  if (text == "truth")
    throw InputError(
        "localization 'truth' would give the agent ground truth; expected 'odom' "
        "or 'pf' (truth_in_info=True puts the truth in info, for evaluation)");
  throw InputError("localization '" + text + "': expected 'odom' or 'pf'");
}

Pose2 startFrom(const EnvArgs& args, const LoadedMap& map, const Config& config) {
  const DistanceField field(map.grid);
  checkMapFitsRobot(map, field, config.robot.radius_m);
  std::optional<Pose2> requested;
  if (args.start) {
    const std::vector<double>& s = *args.start;
    if (s.size() != 2 && s.size() != 3)
      throw InputError("start: expected (x, y) or (x, y, theta) in m, m, rad");
    requested = Pose2{s[0], s[1], s.size() == 3 ? normalizeAngle(s[2]) : 0.0};
  }
  return chooseStartPose(requested, map, field, config.robot.radius_m);
}

template <class T>
py::array_t<T> array(std::size_t n, std::vector<py::ssize_t> shape) {
  if (n > 0) shape.insert(shape.begin(), static_cast<py::ssize_t>(n));
  return py::array_t<T>(shape);
}

// The buffer of an array made here (writeable by construction); data() reads no Python state,
// so worker threads may call it without the GIL.
template <class T>
T* writable(const py::array_t<T>& a) {
  return const_cast<T*>(a.data());
}

}  // namespace

EnvWorld makeWorld(const EnvArgs& args) {
  EnvWorld world;
  AgentEnvSpec& spec = world.spec;
  spec.config = loadConfig(args.config_path, args.overrides);
  const Config& c = spec.config;
  world.map = std::make_shared<const LoadedMap>(loadMap(
      args.map_path, {c.map.resolution_m, c.map.negate, c.map.occupied_thresh, c.map.free_thresh}));
  spec.grid = &world.map->grid;
  spec.glass = &world.map->glass;
  spec.start = startFrom(args, *world.map, c);
  spec.action = parseAction(args.action);
  spec.localization = parseLocalization(args.localization);
  spec.camera = args.camera;
  spec.detections = args.detections;
  world.truth_in_info = args.truth_in_info;
  return world;
}

std::uint64_t SeedSequence::next(const std::optional<std::uint64_t>& seed) {
  if (seed) {
    base_ = *seed;
    resets_ = 0;
    started_ = true;
    return base_;
  }
  if (!started_) {
    started_ = true;
    return base_;
  }
  return deriveSeed(base_, "reset " + std::to_string(++resets_));
}

ObservationArrays::ObservationArrays(const AgentEnv& env, std::size_t n)
    : beams(static_cast<std::size_t>(env.beams())),
      camera_bytes(static_cast<std::size_t>(env.cameraWidth()) * env.cameraHeight() * 3),
      detections(static_cast<std::size_t>(env.maxDetections())),
      lidar(array<float>(n, {static_cast<py::ssize_t>(beams)})),
      odometry(array<double>(n, {3})),
      velocity(array<double>(n, {2})),
      has_estimate(env.spec().localization == LocalizationMode::kParticleFilter),
      has_camera(env.hasCamera()),
      has_detections(env.spec().detections) {
  if (has_estimate) estimate = array<double>(n, {3});
  if (has_camera) camera = array<std::uint8_t>(n, {env.cameraHeight(), env.cameraWidth(), 3});
  if (has_detections) {
    detection_rows = array<float>(n, {static_cast<py::ssize_t>(detections), 2});
    detection_count = array<std::int32_t>(n, {});
  }
}

ObservationBuffers ObservationArrays::row(std::size_t i) const {
  ObservationBuffers b;
  b.lidar = writable(lidar) + i * beams;
  b.odometry = writable(odometry) + i * 3;
  b.velocity = writable(velocity) + i * 2;
  if (has_estimate) b.estimate = writable(estimate) + i * 3;
  if (has_camera) b.camera = writable(camera) + i * camera_bytes;
  if (has_detections) {
    b.detections = writable(detection_rows) + i * detections * 2;
    b.detection_count = writable(detection_count) + i;
  }
  return b;
}

py::dict ObservationArrays::dict() const {
  py::dict d;
  d["lidar"] = lidar;
  d["odometry"] = odometry;
  d["velocity"] = velocity;
  if (has_estimate) d["estimate"] = estimate;
  if (has_camera) d["camera"] = camera;
  if (has_detections) {
    d["detections"] = detection_rows;
    d["detection_count"] = detection_count;
  }
  return d;
}

std::array<double, 2> actionFrom(const py::handle& action) {
  py::array a = py::array::ensure(action);
  if (!a)
    throw InputError("action: expected 2 real numbers, got " +
                     py::repr(action).cast<std::string>());
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError("action: expected a real dtype (float or int), got " +
                     py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 1 || a.shape(0) != 2)
    throw InputError("action: expected shape (2,), got " +
                     py::str(py::tuple(a.attr("shape"))).cast<std::string>());
  const auto values = py::array_t<double, py::array::forcecast>::ensure(a);
  return {values.at(0), values.at(1)};
}

py::dict truthOf(const AgentEnv& env) {
  py::dict truth;
  const Simulator& sim = env.episode()->simulator();
  const Pose2 pose = sim.truePose();
  py::array_t<double> p(3);
  p.mutable_at(0) = pose.x;
  p.mutable_at(1) = pose.y;
  p.mutable_at(2) = pose.theta;
  truth["pose"] = p;
  const std::vector<Marble>& marbles = sim.marbles();
  py::array_t<double> m({static_cast<py::ssize_t>(marbles.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < marbles.size(); ++i) {
    m.mutable_at(i, 0) = marbles[i].position.x;
    m.mutable_at(i, 1) = marbles[i].position.y;
    m.mutable_at(i, 2) = marbles[i].collected ? 1.0 : 0.0;
  }
  truth["marbles"] = m;
  return truth;
}

py::dict infoOf(const AgentEnv& env, const AgentStepResult& step, bool truth_in_info) {
  py::dict info;
  info["t_s"] = env.timeS();
  info["ticks"] = env.ticks();
  info["seed"] = env.seed();
  info["marbles_collected"] = env.marblesCollected();
  info["marbles_total"] = env.marblesPlaced();
  info["collisions"] = env.collisions();
  info["step_marbles"] = step.marbles;
  info["step_collisions"] = step.collisions;
  info["step_ticks"] = step.ticks;
  if (truth_in_info) info["truth"] = truthOf(env);
  return info;
}

}  // namespace marblebot::python
