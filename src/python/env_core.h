#pragma once
// The C++ cores behind marblebot.Env and marblebot.VectorEnv (src/python/marblebot/env.py):
// the world they are made from, observations as numpy arrays written in place, the seed of
// each episode. Python-facing: errors are InputError / RunError, turned into ValueError /
// RuntimeError by the module (module.cpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marblebot/map/occupancy_grid.h"
#include "marblebot/runner/agent_env.h"

namespace marblebot::python {

namespace py = pybind11;

/// What Env(...) and VectorEnv(...) are made from (the keyword arguments, paths resolved).
struct EnvArgs {
  std::string map_path;
  std::string config_path;                   ///< empty: the built-in defaults
  std::vector<std::string> overrides;        ///< "section.key=value", applied in order
  std::optional<std::vector<double>> start;  ///< x, y[, theta]; none: the map's, else the most open
  std::string action = "velocity";           ///< "velocity" | "wheels"
  std::string localization = "odom";         ///< "odom" | "pf"
  bool camera = false;
  bool detections = false;
  bool truth_in_info = false;
};

/// The map (shared by the envs of a VectorEnv, read only) and the spec every env is made with.
struct EnvWorld {
  std::shared_ptr<const LoadedMap> map;
  AgentEnvSpec spec;
  bool truth_in_info = false;
};

/// Loads the config and the map, chooses the start; InputError naming what is wrong.
EnvWorld makeWorld(const EnvArgs& args);

/// The seed of each episode, Gymnasium's way: reset(seed) starts from that seed; each reset
/// without one continues the sequence (deriveSeed(base, "reset N")), so episodes differ.
class SeedSequence {
 public:
  explicit SeedSequence(std::uint64_t base) : base_(base) {}
  std::uint64_t next(const std::optional<std::uint64_t>& seed);

 private:
  std::uint64_t base_;
  std::uint64_t resets_ = 0;
  bool started_ = false;
};

/// Fresh observation arrays for `n` envs (n = 0: unstacked, one env): the keys the env has.
struct ObservationArrays {
  ObservationArrays(const AgentEnv& env, std::size_t n);
  /// Buffers of env i's row (i = 0 when unstacked).
  ObservationBuffers row(std::size_t i) const;
  py::dict dict() const;

  std::size_t beams, camera_bytes, detections;
  py::array_t<float> lidar, detection_rows;
  py::array_t<double> odometry, velocity, estimate;
  py::array_t<std::uint8_t> camera;
  py::array_t<std::int32_t> detection_count;
  bool has_estimate, has_camera, has_detections;
};

/// The action as two doubles: a numpy array or sequence of 2 real numbers. ValueError (as
/// InputError) naming the shape or dtype otherwise.
std::array<double, 2> actionFrom(const py::handle& action);

/// info of one env: time, ticks, seed, counts, this step's counts; "truth" (pose, marbles
/// x, y, collected) only with truth_in_info.
py::dict infoOf(const AgentEnv& env, const AgentStepResult& step, bool truth_in_info);

/// Ground truth for evaluation: pose (3,) and marbles (M, 3: x, y, collected).
py::dict truthOf(const AgentEnv& env);

void bindEnv(py::module_& m);
void bindVectorEnv(py::module_& m);
void bindStack(py::module_& m);

}  // namespace marblebot::python
