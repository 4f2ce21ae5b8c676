// marblebot._marblebot.VectorCore: n AgentEnvs stepped together on worker threads with the
// GIL released; observations are written straight into stacked numpy arrays (one allocation
// per key and step). Finished envs reset on their next step (Gymnasium's next-step autoreset):
// that step ignores their action and returns the new episode's first observation, reward 0.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>

#include "env_core.h"
#include "marblebot/core/error.h"
#include "worker_pool.h"

namespace marblebot::python {
namespace {

class VectorCore {
 public:
  VectorCore(int n, const EnvArgs& args, std::optional<std::uint64_t> seed, int threads)
      : world_(makeWorld(args)) {
    if (n < 1) throw InputError("VectorEnv: n = " + std::to_string(n) + "; expected at least 1");
    const std::uint64_t base = seed.value_or(world_.spec.config.sim.seed);
    for (int i = 0; i < n; ++i) {
      envs_.push_back(std::make_unique<AgentEnv>(world_.spec));  // one shared, read-only map
      seeds_.emplace_back(base + static_cast<std::uint64_t>(i));
    }
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    pool_ = std::make_unique<WorkerPool>(std::min(threads, n));
    results_.resize(envs_.size());
    resetting_.assign(envs_.size(), 1);
  }

  std::size_t size() const { return envs_.size(); }

  /// seeds: None (each env continues its sequence), one int (env i gets seed + i) or n ints.
  py::tuple reset(const py::object& seeds) {
    const std::vector<std::uint64_t> chosen = episodeSeeds(seeds);
    std::fill(resetting_.begin(), resetting_.end(), 1);
    ObservationArrays obs(*envs_[0], size());
    {
      py::gil_scoped_release release;
      pool_->run(size(), [&](std::size_t i) {
        envs_[i]->reset(chosen[i]);
        envs_[i]->observe(obs.row(i));
        results_[i] = {};
      });
    }
    std::fill(resetting_.begin(), resetting_.end(), 0);
    return py::make_tuple(obs.dict(), infos());
  }

  py::tuple step(const py::handle& actions) {
    const std::vector<std::array<double, 2>> a = actionsFrom(actions);
    std::vector<std::uint64_t> autoreset(size(), 0);
    for (std::size_t i = 0; i < size(); ++i)
      if (envs_[i]->done()) autoreset[i] = seeds_[i].next(std::nullopt);
    ObservationArrays obs(*envs_[0], size());
    py::array_t<double> reward(static_cast<py::ssize_t>(size()));
    py::array_t<bool> terminated(static_cast<py::ssize_t>(size()));
    py::array_t<bool> truncated(static_cast<py::ssize_t>(size()));
    double* r = reward.mutable_data();
    bool* te = terminated.mutable_data();
    bool* tr = truncated.mutable_data();
    {
      py::gil_scoped_release release;
      pool_->run(size(), [&](std::size_t i) {
        AgentEnv& env = *envs_[i];
        resetting_[i] = env.done() ? 1 : 0;
        if (resetting_[i]) {
          env.reset(autoreset[i]);
          results_[i] = {};
        } else {
          results_[i] = env.step(a[i]);
        }
        env.observe(obs.row(i));
        r[i] = results_[i].reward;
        te[i] = results_[i].terminated;
        tr[i] = results_[i].truncated;
      });
    }
    return py::make_tuple(obs.dict(), reward, terminated, truncated, infos());
  }

  const AgentEnv& env(std::size_t i) const { return *envs_.at(i); }
  int threads() const { return pool_->threads(); }

 private:
  std::vector<std::uint64_t> episodeSeeds(const py::object& seeds) {
    std::vector<std::optional<std::uint64_t>> given(size());
    if (py::isinstance<py::int_>(seeds)) {
      const auto first = seeds.cast<std::uint64_t>();
      for (std::size_t i = 0; i < size(); ++i) given[i] = first + i;
    } else if (!seeds.is_none()) {
      const auto list = seeds.cast<std::vector<std::uint64_t>>();
      if (list.size() != size())
        throw InputError("VectorEnv.reset: " + std::to_string(list.size()) + " seeds for " +
                         std::to_string(size()) + " envs");
      for (std::size_t i = 0; i < size(); ++i) given[i] = list[i];
    }
    std::vector<std::uint64_t> out(size());
    for (std::size_t i = 0; i < size(); ++i) out[i] = seeds_[i].next(given[i]);
    return out;
  }

  std::vector<std::array<double, 2>> actionsFrom(const py::handle& actions) {
    py::array a = py::array::ensure(actions);
    if (!a)
      throw InputError("actions: expected an array of shape (" + std::to_string(size()) + ", 2)");
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw InputError("actions: expected a real dtype (float or int), got " +
                       py::str(a.dtype()).cast<std::string>());
    if (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(size()) || a.shape(1) != 2)
      throw InputError("actions: expected shape (" + std::to_string(size()) + ", 2), got " +
                       py::str(py::tuple(a.attr("shape"))).cast<std::string>());
    const auto values = py::array_t<double, py::array::forcecast>::ensure(a);
    auto v = values.unchecked<2>();
    std::vector<std::array<double, 2>> out(size());
    for (std::size_t i = 0; i < size(); ++i) {
      out[i] = {v(i, 0), v(i, 1)};
      if (!envs_[i]->done() && (!std::isfinite(out[i][0]) || !std::isfinite(out[i][1])))
        throw InputError("actions[" + std::to_string(i) +
                         "] is not finite; expected two finite "
                         "numbers");
      if (!envs_[i]->started())
        throw RunError("VectorEnv.step() before reset(): call reset() first");
    }
    return out;
  }

  // Stacked per-env info: time, counts and (truth_in_info) the true poses and marbles.
  py::dict infos() const {
    const auto n = static_cast<py::ssize_t>(size());
    py::array_t<double> t(n), pose({n, py::ssize_t{3}});
    py::array_t<std::int64_t> seed(n), marbles(n), collisions(n), step_marbles(n),
        step_collisions(n);
    py::array_t<bool> reset(n);
    for (std::size_t i = 0; i < size(); ++i) {
      const AgentEnv& e = *envs_[i];
      t.mutable_at(i) = e.timeS();
      seed.mutable_at(i) = static_cast<std::int64_t>(e.seed());
      marbles.mutable_at(i) = e.marblesCollected();
      collisions.mutable_at(i) = e.collisions();
      step_marbles.mutable_at(i) = results_[i].marbles;
      step_collisions.mutable_at(i) = results_[i].collisions;
      reset.mutable_at(i) = resetting_[i] != 0;
    }
    py::dict info;
    info["t_s"] = t;
    info["seed"] = seed;
    info["marbles_collected"] = marbles;
    info["collisions"] = collisions;
    info["step_marbles"] = step_marbles;
    info["step_collisions"] = step_collisions;
    info["reset"] = reset;
    if (world_.truth_in_info) {
      py::list truth;
      for (std::size_t i = 0; i < size(); ++i) truth.append(truthOf(*envs_[i]));
      info["truth"] = truth;
    }
    return info;
  }

  EnvWorld world_;
  std::vector<std::unique_ptr<AgentEnv>> envs_;
  std::vector<SeedSequence> seeds_;
  std::vector<AgentStepResult> results_;
  std::vector<char> resetting_;
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace

void bindVectorEnv(py::module_& m) {
  py::class_<VectorCore>(m, "VectorCore", "The C++ environments behind marblebot.VectorEnv")
      .def(py::init<int, const EnvArgs&, std::optional<std::uint64_t>, int>(), py::arg("n"),
           py::arg("args"), py::arg("seed") = py::none(), py::arg("threads") = 0)
      .def("reset", &VectorCore::reset, py::arg("seed") = py::none(),
           "New episodes -> (obs, infos), arrays stacked along axis 0")
      .def("step", &VectorCore::step, py::arg("actions"),
           "Steps every env (n x 2 actions) -> (obs, rewards, terminated, truncated, infos)")
      .def_property_readonly("num_envs", &VectorCore::size)
      .def_property_readonly("threads", &VectorCore::threads)
      .def_property_readonly("beams", [](const VectorCore& v) { return v.env(0).beams(); })
      .def_property_readonly(
          "range_max_m",
          [](const VectorCore& v) { return v.env(0).spec().config.lidar.range_max_m; })
      .def_property_readonly("action_low", [](const VectorCore& v) { return v.env(0).actionLow(); })
      .def_property_readonly("action_high",
                             [](const VectorCore& v) { return v.env(0).actionHigh(); })
      .def_property_readonly("has_camera", [](const VectorCore& v) { return v.env(0).hasCamera(); })
      .def_property_readonly("has_detections",
                             [](const VectorCore& v) { return v.env(0).spec().detections; })
      .def_property_readonly("has_estimate",
                             [](const VectorCore& v) {
                               return v.env(0).spec().localization ==
                                      LocalizationMode::kParticleFilter;
                             })
      .def_property_readonly("camera_shape",
                             [](const VectorCore& v) {
                               return py::make_tuple(v.env(0).cameraHeight(),
                                                     v.env(0).cameraWidth(), 3);
                             })
      .def_property_readonly("max_detections",
                             [](const VectorCore& v) { return v.env(0).maxDetections(); });
}

}  // namespace marblebot::python
