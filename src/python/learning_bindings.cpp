// marblebot.qlearn and marblebot.MarbleGame: the learning module on a road map (seed section
// 6), trained in C++ against the exact optimum, or stepped from a Python agent.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>

#include "env_core.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/qlearn_experiment.h"
#include "marblebot/learning/marble_game.h"
#include "marblebot/learning/optimal_policy.h"
#include "marblebot/learning/q_learning.h"

namespace marblebot::python {
namespace {

using learning::MarbleGame;
using learning::QTable;
using learning::RoadMap;

/// A MarbleGame that owns its road map and its random stream.
class GameCore {
 public:
  GameCore(const std::string& roadmap, std::uint64_t seed, int max_moves, double move_cost)
      : map_(std::make_shared<RoadMap>(learning::loadRoadMap(roadmap))),
        options_{learning::kSeedTotalReward, max_moves, move_cost},
        random_(seed, "python.marble_game") {
    learning::validateGameOptions(options_);
    game_ = std::make_unique<MarbleGame>(*map_, options_);
  }
  py::tuple reset() {
    game_->reset(random_);
    return py::make_tuple(game_->node(), game_->visited());
  }
  py::tuple step(int action) {
    if (game_->done()) throw RunError("MarbleGame.step() after the episode ended: reset() first");
    if (action < 0 || action >= map_->degree(game_->node()))
      throw InputError("action " + std::to_string(action) + ": node " +
                       std::to_string(game_->node()) + " has " +
                       std::to_string(map_->degree(game_->node())) + " neighbours");
    const double reward = game_->step(action);
    return py::make_tuple(game_->node(), game_->visited(), reward, game_->allVisited(),
                          game_->timedOut() && !game_->allVisited());
  }
  const RoadMap& map() const { return *map_; }
  const MarbleGame& game() const { return *game_; }
  const learning::GameOptions& options() const { return options_; }

 private:
  std::shared_ptr<RoadMap> map_;
  learning::GameOptions options_;
  RandomStream random_;
  std::unique_ptr<MarbleGame> game_;
};

py::dict curveDict(const std::vector<learning::LearningCurvePoint>& curve) {
  std::vector<int> episode;
  std::vector<double> mean_return, greedy_return, epsilon;
  for (const learning::LearningCurvePoint& p : curve) {
    episode.push_back(p.episode);
    mean_return.push_back(p.mean_return);
    greedy_return.push_back(p.greedy_return);
    epsilon.push_back(p.epsilon);
  }
  py::dict out;
  out["episode"] = py::array(py::cast(episode));
  out["mean_return"] = py::array(py::cast(mean_return));
  out["greedy_return"] = py::array(py::cast(greedy_return));
  out["epsilon"] = py::array(py::cast(epsilon));
  return out;
}

// Trains on the road map (eval::runQlearn: Q-learning, the exact optimum, Monte Carlo of both).
py::dict qlearn(const std::string& roadmap, const eval::QlearnOptions& options) {
  options.validate();
  const RoadMap map = learning::loadRoadMap(roadmap);
  std::unique_ptr<eval::QlearnResult> r;
  {
    py::gil_scoped_release release;
    r = std::make_unique<eval::QlearnResult>(eval::runQlearn(map, options));
  }
  auto table = std::make_shared<QTable>(std::move(r->trained.table));
  py::dict out;
  out["learned_return"] = r->learned_return;
  out["optimal_return"] = r->optimal.optimal_return;
  out["ratio"] = r->ratio();
  out["learned_walk"] = r->learned_walk;
  out["optimal_walk"] = r->optimal_walk;
  out["learned_mean_marbles"] = r->learned_mc.mean_marbles;
  out["optimal_mean_marbles"] = r->optimal_mc.mean_marbles;
  out["updates"] = r->trained.updates;
  out["episodes"] = r->trained.episodes;
  out["curve"] = curveDict(r->trained.curve);
  out["q_table"] = py::cast(table);
  std::vector<std::string> ids;
  for (const learning::RoadMapNode& n : map.nodes) ids.push_back(n.id);
  out["node_ids"] = ids;
  out["neighbours"] = map.neighbours;
  out["start"] = map.start;
  return out;
}

void bindQlearnOptions(py::module_& m) {
  using learning::QLearningOptions;
  py::class_<eval::QlearnOptions>(m, "QlearnOptions", "Options of marblebot.qlearn")
      .def(py::init<>())
      .def_readwrite("seed", &eval::QlearnOptions::seed)
      .def_readwrite("eval_episodes", &eval::QlearnOptions::eval_episodes)
      .def_readwrite("k_moves", &eval::QlearnOptions::k_moves)
      .def_property(
          "episodes", [](const eval::QlearnOptions& o) { return o.learning.episodes; },
          [](eval::QlearnOptions& o, int v) { o.learning.episodes = v; })
      .def_property(
          "alpha", [](const eval::QlearnOptions& o) { return o.learning.alpha; },
          [](eval::QlearnOptions& o, double v) { o.learning.alpha = v; })
      .def_property(
          "alpha_schedule",
          [](const eval::QlearnOptions& o) {
            return learning::scheduleName(o.learning.alpha_schedule);
          },
          [](eval::QlearnOptions& o, const std::string& v) {
            o.learning.alpha_schedule = learning::parseSchedule(v, "alpha_schedule");
          })
      .def_property(
          "alpha_final", [](const eval::QlearnOptions& o) { return o.learning.alpha_final; },
          [](eval::QlearnOptions& o, double v) { o.learning.alpha_final = v; })
      .def_property(
          "gamma", [](const eval::QlearnOptions& o) { return o.learning.gamma; },
          [](eval::QlearnOptions& o, double v) { o.learning.gamma = v; })
      .def_property(
          "epsilon", [](const eval::QlearnOptions& o) { return o.learning.epsilon; },
          [](eval::QlearnOptions& o, double v) { o.learning.epsilon = v; })
      .def_property(
          "epsilon_schedule",
          [](const eval::QlearnOptions& o) {
            return learning::scheduleName(o.learning.epsilon_schedule);
          },
          [](eval::QlearnOptions& o, const std::string& v) {
            o.learning.epsilon_schedule = learning::parseSchedule(v, "epsilon_schedule");
          })
      .def_property(
          "epsilon_final", [](const eval::QlearnOptions& o) { return o.learning.epsilon_final; },
          [](eval::QlearnOptions& o, double v) { o.learning.epsilon_final = v; })
      .def_property(
          "initial_q", [](const eval::QlearnOptions& o) { return o.learning.initial_q; },
          [](eval::QlearnOptions& o, double v) { o.learning.initial_q = v; })
      .def_property(
          "max_moves", [](const eval::QlearnOptions& o) { return o.learning.game.max_moves; },
          [](eval::QlearnOptions& o, int v) { o.learning.game.max_moves = v; });
}

void bindGame(py::module_& m) {
  py::class_<QTable, std::shared_ptr<QTable>>(m, "QTable", "A learned Q table (dense, float)")
      .def(
          "values",
          [](const QTable& q, int node, std::uint32_t visited) {
            const float* v = q.values(node, visited);
            return py::array_t<float>(q.degree(node), v);
          },
          py::arg("node"), py::arg("visited"), "Q values of the node's moves (a copy)")
      .def("greedy_action", &QTable::greedyAction, py::arg("node"), py::arg("visited"))
      .def_property_readonly("size", &QTable::valueCount);
  py::class_<GameCore>(m, "MarbleGame",
                       "The seed's marble game on a road map (learning/marble_game.h)")
      .def(py::init<const std::string&, std::uint64_t, int, double>(), py::arg("roadmap"),
           py::arg("seed") = 1, py::arg("max_moves") = 200, py::arg("move_cost_per_m") = 0.0)
      .def("reset", &GameCore::reset, "New rewards, agent on the start -> (node, visited)")
      .def("step", &GameCore::step, py::arg("action"),
           "Move to neighbour number `action` -> (node, visited, reward, terminated, truncated)")
      .def("neighbours", [](const GameCore& g, int node) { return g.map().neighbours.at(node); })
      .def_property_readonly("nodes", [](const GameCore& g) { return g.map().size(); })
      .def_property_readonly("start", [](const GameCore& g) { return g.map().start; })
      .def_property_readonly("node", [](const GameCore& g) { return g.game().node(); })
      .def_property_readonly("visited", [](const GameCore& g) { return g.game().visited(); })
      .def_property_readonly("rewards", [](const GameCore& g) { return g.game().rewards(); })
      .def(
          "optimal_return",
          [](const GameCore& g, double gamma) {
            return learning::solveOptimalPolicy(g.map(), gamma, g.options()).optimal_return;
          },
          py::arg("gamma"), "The exact optimal expected discounted return (dynamic programming)")
      .def(
          "expected_return",
          [](const GameCore& g, const std::function<int(int, std::uint32_t)>& policy,
             double gamma) {
            return learning::expectedPolicyReturn(g.map(), policy, gamma, g.options());
          },
          py::arg("policy"), py::arg("gamma"),
          "Exact expected discounted return of a deterministic policy(node, visited) -> action");
}

}  // namespace

void bindLearning(py::module_& m) {
  bindQlearnOptions(m);
  bindGame(m);
  m.def("qlearn", &qlearn, py::arg("roadmap"), py::arg("options"),
        "Q-learning on a road map against the exact optimum (eval::runQlearn)");
}

}  // namespace marblebot::python
