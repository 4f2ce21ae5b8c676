// Paths on the distance field. See include/marblebot/planning/path_planner.h.
#include "marblebot/planning/path_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "grid_planner.h"
#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"

namespace marblebot {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/// OMPL's seed is process-wide and must be set before its first random number generator.
void seedOmplOnce(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ULL + 1));
  });
}

std::vector<Point2> toPoints(const og::PathGeometric& path) {
  std::vector<Point2> points;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* s = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    points.push_back({s->values[0], s->values[1]});
  }
  return points;
}

Point2 toPoint(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return {s->values[0], s->values[1]};
}

// Motions checked exactly (never optimistic) with the segment bound, instead of OMPL's
// sampling at a resolution. A motion from or to the query's start or goal, which may sit exactly
// at the clearance (room nodes do), where no bound can certify a segment leaving it, is
// checked as the grid planner joins a query's end to its lattice (GridPlanner::joinClear).
class ClearanceMotionValidator final : public ob::MotionValidator {
 public:
  ClearanceMotionValidator(const ob::SpaceInformationPtr& si,
                           const planning_detail::GridPlanner& grid)
      : ob::MotionValidator(si), grid_(grid) {}
  void setQuery(Point2 from, Point2 to) { from_ = from, to_ = to; }
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const Point2 p = toPoint(a), q = toPoint(b);
    bool ok = grid_.segmentClear(p, q);
    if (!ok && (isEnd(p) || isEnd(q)))
      ok = isEnd(p) ? grid_.joinClear(p, q) : grid_.joinClear(q, p);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    if (checkMotion(a, b)) return true;
    si_->copyState(last.first, a);  // conservative: no progress along an invalid motion
    last.second = 0.0;
    return false;
  }

 private:
  bool isEnd(Point2 p) const {
    return (p.x == from_.x && p.y == from_.y) || (p.x == to_.x && p.y == to_.y);
  }
  const planning_detail::GridPlanner& grid_;
  Point2 from_{std::nan(""), std::nan("")}, to_{std::nan(""), std::nan("")};
};

// OMPL's path simplifier with a random stream seeded per query (not the process-wide one), so
// the shortening of a path depends on the query only.
class SeededPathSimplifier final : public og::PathSimplifier {
 public:
  SeededPathSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// An OMPL termination condition that counts its own evaluations: one per planner iteration.
ob::PlannerTerminationCondition iterationBudget(int iterations) {
  auto count = std::make_shared<int>(0);
  return ob::PlannerTerminationCondition([count, iterations] { return ++*count > iterations; });
}

}  // namespace

PlannerKind parsePlannerKind(const std::string& text, const std::string& flag) {
  if (text == "ompl") return PlannerKind::kOmpl;
  if (text == "straight") return PlannerKind::kStraight;
  throw InputError(flag + " " + text + ": expected ompl or straight");
}

PlanningAlgorithm parsePlanningAlgorithm(const std::string& text, const std::string& key) {
  if (text == "grid") return PlanningAlgorithm::kGrid;
  if (text == "rrt_connect") return PlanningAlgorithm::kRrtConnect;
  if (text == "lazy_prm_star") return PlanningAlgorithm::kLazyPrmStar;
  throw InputError(key + " = " + text + ": expected grid, rrt_connect or lazy_prm_star");
}

const char* planningAlgorithmName(PlanningAlgorithm algorithm) {
  switch (algorithm) {
    case PlanningAlgorithm::kGrid:
      return "grid";
    case PlanningAlgorithm::kRrtConnect:
      return "rrt_connect";
    case PlanningAlgorithm::kLazyPrmStar:
      return "lazy_prm_star";
  }
  return "grid";
}

std::string planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kBudgetExhausted:
      return "budget_exhausted";
    case PlanStatus::kStraightBlocked:
      return "straight_blocked";
  }
  return "unknown";
}

void PlannerOptions::validate() const {
  std::ostringstream s;
  if (!(clearance_m > 0 && clearance_m <= 10))
    s << "planner clearance " << clearance_m << " m: expected (0, 10]";
  else if (!(grid_cell_m > 0 && grid_cell_m <= 10))
    s << "planning.grid_cell_m = " << grid_cell_m << ": expected (0, 10]";
  else if (max_iterations < 1 || max_iterations > 100000000)
    s << "planning.max_iterations = " << max_iterations << ": expected 1 .. 1e8";
  else if (!(preferred_clearance_m >= 0 && preferred_clearance_m <= 10))
    s << "planner preferred clearance " << preferred_clearance_m << " m: expected [0, 10]";
  else if (!(clearance_cost_weight >= 0 && clearance_cost_weight <= 100))
    s << "planner clearance cost weight " << clearance_cost_weight << ": expected [0, 100]";
  if (!s.str().empty()) throw InputError(s.str());
}

PlannerOptions plannerOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms,
                                        const PlanningConfig& planning, std::uint64_t seed,
                                        PlannerKind kind) {
  PlannerOptions o;
  o.kind = kind;
  o.algorithm = parsePlanningAlgorithm(planning.algorithm);
  o.clearance_m = robot.radius_m + rooms.clearance_margin_m;
  o.grid_cell_m = planning.grid_cell_m;
  o.max_iterations = planning.max_iterations;
  o.simplify = planning.simplify;
  o.seed = seed;
  return o;
}

PlannerOptions plannerOptionsFromConfig(const Config& config, PlannerKind kind) {
  return plannerOptionsFromConfig(config.robot, config.rooms, config.planning, config.sim.seed,
                                  kind);
}

double pathLength(const std::vector<Point2>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return length;
}

double pathClearance(const DistanceField& field, const std::vector<Point2>& path, double step_m) {
  if (path.empty()) return 0.0;
  double minimum = field.atWorld(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2 a = path[i - 1], b = path[i];
    const int steps =
        std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step_m)));
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      minimum = std::min(minimum, field.atWorld({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}));
    }
  }
  return minimum;
}

double pathClearanceBound(const OccupancyGrid& grid, const DistanceField& field,
                          const std::vector<Point2>& path) {
  if (path.empty()) return 0.0;
  if (path.size() == 1) return segmentClearanceBound(grid, field, path[0], path[0]);
  double minimum = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i)
    minimum = std::min(minimum, segmentClearanceBound(grid, field, path[i - 1], path[i]));
  return minimum;
}

struct PathPlanner::Impl {
  const OccupancyGrid& grid;
  DistanceField field;  // shares the tables of the field given
  PlannerOptions options;
  planning_detail::GridPlanner lattice;
  std::unique_ptr<og::SimpleSetup> setup;  // rrt_connect / lazy_prm_star
  std::shared_ptr<ClearanceMotionValidator> motion_validator;
  std::uint64_t queries = 0;

  Impl(const OccupancyGrid& g, const DistanceField& f, const PlannerOptions& o)
      : grid(g),
        field(f),
        options(o),
        lattice(g, field, o.clearance_m,
                std::max(1, static_cast<int>(std::lround(o.grid_cell_m / g.resolution()))),
                {o.preferred_clearance_m, o.clearance_cost_weight}) {
    if (options.kind == PlannerKind::kOmpl && options.algorithm != PlanningAlgorithm::kGrid)
      makeOmplSetup();
  }

  void makeOmplSetup() {
    seedOmplOnce(options.seed);
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, grid.origin().x);
    bounds.setHigh(0, grid.origin().x + grid.widthMetres());
    bounds.setLow(1, grid.origin().y);
    bounds.setHigh(1, grid.origin().y + grid.heightMetres());
    space->setBounds(bounds);
    setup = std::make_unique<og::SimpleSetup>(space);
    const double clearance = options.clearance_m;
    setup->setStateValidityChecker([this, clearance](const ob::State* state) {
      return field.atWorld(toPoint(state)) >= clearance;
    });
    const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
    motion_validator = std::make_shared<ClearanceMotionValidator>(si, lattice);
    si->setMotionValidator(motion_validator);
    if (options.algorithm == PlanningAlgorithm::kRrtConnect)
      setup->setPlanner(std::make_shared<og::RRTConnect>(si));
    else
      setup->setPlanner(std::make_shared<og::LazyPRMstar>(si));
    // Any path satisfies the objective: LazyPRM* then returns its first solution (it adds its
    // solution to the problem only when its loop ends, so the exact-solution condition below
    // would never end it, and every query would spend the whole budget).
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    setup->setOptimizationObjective(objective);
    setup->setup();
  }

  bool valid(Point2 p) const {
    return std::isfinite(p.x) && std::isfinite(p.y) && field.atWorld(p) >= options.clearance_m;
  }

  PlanResult finish(std::vector<Point2> points, PlanStatus status) const {
    PlanResult r;
    r.status = status;
    r.waypoints = std::move(points);
    r.length_m = pathLength(r.waypoints);
    r.min_clearance_m = pathClearanceBound(grid, field, r.waypoints);
    return r;
  }

  PlanResult planGrid(Point2 from, Point2 to) const {
    planning_detail::GridSearchStats stats;
    std::optional<std::vector<Point2>> path = lattice.plan(from, to, &stats);
    PlanResult r =
        path ? finish(std::move(*path), PlanStatus::kOk) : finish({}, PlanStatus::kNoPath);
    r.expansions = stats.expansions;
    return r;
  }

  PlanResult planOmpl(Point2 from, Point2 to) {
    ob::ScopedState<ob::RealVectorStateSpace> start(setup->getStateSpace()), goal(start);
    start[0] = from.x, start[1] = from.y;
    goal[0] = to.x, goal[1] = to.y;
    if (options.algorithm == PlanningAlgorithm::kLazyPrmStar)
      setup->getPlanner()->clearQuery();  // keeps the roadmap
    else
      setup->clear();
    setup->getProblemDefinition()->clearSolutionPaths();
    setup->setStartAndGoalStates(start, goal);
    motion_validator->setQuery(toPoint(start.get()), toPoint(goal.get()));
    // The first exact solution ends the query (LazyPRM* would go on improving it until the
    // budget is spent; the roadmap it has grown is kept for the next query).
    const ob::PlannerStatus solved = setup->solve(ob::plannerOrTerminationCondition(
        iterationBudget(options.max_iterations),
        ob::exactSolnPlannerTerminationCondition(setup->getProblemDefinition())));
    if (solved != ob::PlannerStatus::EXACT_SOLUTION)
      return finish({}, PlanStatus::kBudgetExhausted);
    og::PathGeometric path = setup->getSolutionPath();
    if (options.simplify) {
      SeededPathSimplifier simplifier(setup->getSpaceInformation(),
                                      static_cast<std::uint_fast32_t>(options.seed + queries));
      for (int round = 0; round < 5; ++round) {
        const bool a = simplifier.reduceVertices(path, 0, 0, 0.33);
        const bool b = simplifier.shortcutPath(path, 0, 0, 0.33, 0.005);
        if (!a && !b) break;
      }
      simplifier.collapseCloseVertices(path);
    }
    return finish(toPoints(path), PlanStatus::kOk);
  }
};

PathPlanner::PathPlanner(const OccupancyGrid& grid, const DistanceField& field,
                         const PlannerOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(grid, field, options);
}

PathPlanner::~PathPlanner() = default;

const PlannerOptions& PathPlanner::options() const {
  return impl_->options;
}

PlanResult PathPlanner::plan(Point2 from, Point2 to) {
  Impl& m = *impl_;
  ++m.queries;
  const std::vector<Point2> straight{from, to};
  if (m.options.kind == PlannerKind::kStraight) {
    PlanResult r = m.finish(straight, PlanStatus::kOk);
    if (r.min_clearance_m < m.options.clearance_m) r.status = PlanStatus::kStraightBlocked;
    return r;
  }
  if (!m.valid(from)) return m.finish({}, PlanStatus::kInvalidStart);
  if (!m.valid(to)) return m.finish({}, PlanStatus::kInvalidGoal);
  if (m.options.algorithm == PlanningAlgorithm::kGrid) return m.planGrid(from, to);
  if (m.lattice.segmentClear(from, to)) return m.finish(straight, PlanStatus::kOk);
  if (!m.lattice.connected(from, to)) return m.finish({}, PlanStatus::kNoPath);
  return m.planOmpl(from, to);
}

}  // namespace marblebot
