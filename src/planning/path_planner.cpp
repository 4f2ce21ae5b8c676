// OMPL paths on the distance field. See include/marblebot/planning/path_planner.h.
#include "marblebot/planning/path_planner.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "marblebot/core/error.h"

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

}  // namespace

PlannerKind parsePlannerKind(const std::string& text, const std::string& flag) {
  if (text == "ompl") return PlannerKind::kOmpl;
  if (text == "straight") return PlannerKind::kStraight;
  throw InputError(flag + " " + text + ": expected ompl or straight");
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
    case PlanStatus::kStraightBlocked:
      return "straight_blocked";
  }
  return "unknown";
}

void PlannerOptions::validate() const {
  std::ostringstream s;
  if (!(clearance_m > 0 && clearance_m <= 10))
    s << "planner clearance " << clearance_m << " m: expected (0, 10]";
  else if (!(time_limit_s > 0 && time_limit_s <= 600))
    s << "planning.time_limit_s = " << time_limit_s << ": expected (0, 600]";
  if (!s.str().empty()) throw InputError(s.str());
}

PlannerOptions plannerOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms,
                                        const PlanningConfig& planning, std::uint64_t seed,
                                        PlannerKind kind) {
  PlannerOptions o;
  o.kind = kind;
  o.clearance_m = robot.radius_m + rooms.clearance_margin_m;
  o.time_limit_s = planning.time_limit_s;
  o.simplify = planning.simplify;
  o.smooth = planning.smooth;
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

double pathClearanceOnCells(const OccupancyGrid& grid, const DistanceField& field,
                            const std::vector<Point2>& path) {
  if (path.empty()) return 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double minimum = field.atWorld(path.front());
  const double res = grid.resolution();
  for (std::size_t i = 1; i < path.size(); ++i) {
    // Amanatides & Woo traversal of the cells the segment crosses.
    const Point2 a = path[i - 1], b = path[i];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    CellIndex cell = grid.worldToCell(a);
    const CellIndex last = grid.worldToCell(b);
    minimum = std::min(minimum, field.at(last));
    if (length == 0.0) continue;
    double col, row;
    grid.worldToContinuous(a, col, row);
    const double dc = (b.x - a.x) / length / res, dr = -(b.y - a.y) / length / res;
    const int step_c = dc > 0 ? 1 : -1, step_r = dr > 0 ? 1 : -1;
    double next_c = dc == 0 ? kInf : ((dc > 0 ? cell.col + 1 : cell.col) - col) / dc;
    double next_r = dr == 0 ? kInf : ((dr > 0 ? cell.row + 1 : cell.row) - row) / dr;
    const double delta_c = dc == 0 ? kInf : std::abs(1.0 / dc);
    const double delta_r = dr == 0 ? kInf : std::abs(1.0 / dr);
    while (true) {
      minimum = std::min(minimum, field.at(cell));
      if (cell == last) break;
      const double travelled = std::min(next_c, next_r);
      if (travelled > length) break;
      if (next_c < next_r) {
        next_c += delta_c;
        cell.col += step_c;
      } else {
        next_r += delta_r;
        cell.row += step_r;
      }
    }
  }
  return minimum;
}

struct PathPlanner::Impl {
  OccupancyGrid grid;
  DistanceField field;
  PlannerOptions options;
  Point2 query_from{}, query_to{};
  std::unique_ptr<og::SimpleSetup> setup;

  Impl(const OccupancyGrid& grid, const DistanceField& f, const PlannerOptions& o)
      : grid(grid), field(f), options(o) {
    if (options.kind != PlannerKind::kOmpl) return;
    seedOmplOnce(options.seed);
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, grid.origin().x);
    bounds.setHigh(0, grid.origin().x + grid.widthMetres());
    bounds.setLow(1, grid.origin().y);
    bounds.setHigh(1, grid.origin().y + grid.heightMetres());
    space->setBounds(bounds);
    setup = std::make_unique<og::SimpleSetup>(space);
    // OMPL checks motions at sample points a quarter cell apart; the field changes by at most
    // a cell diagonal between neighbouring cells, so asking 1.5 cells more than the clearance
    // keeps every cell a motion crosses at the clearance (the final check is exact). Within
    // 0.5 m of the query's ends the plain clearance applies, so that nodes close to a wall
    // stay valid starts and goals.
    const double clearance = options.clearance_m;
    const double inflated = clearance + 1.5 * grid.resolution();
    setup->setStateValidityChecker([this, clearance, inflated](const ob::State* state) {
      const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
      const Point2 p{s->values[0], s->values[1]};
      const double d = field.atWorld(p);
      if (d >= inflated) return true;
      const bool near_end = std::hypot(p.x - query_from.x, p.y - query_from.y) < 0.5 ||
                            std::hypot(p.x - query_to.x, p.y - query_to.y) < 0.5;
      return near_end && d >= clearance;
    });
    // Motions are checked every quarter cell.
    const double extent = space->getMaximumExtent();
    setup->getSpaceInformation()->setStateValidityCheckingResolution(
        std::min(0.5, grid.resolution() / 4 / extent));
    setup->setPlanner(std::make_shared<og::RRTConnect>(setup->getSpaceInformation()));
    setup->setup();
  }

  bool valid(Point2 p) const { return field.atWorld(p) >= options.clearance_m; }
  bool keepsClearance(const std::vector<Point2>& path) const {
    return pathClearanceOnCells(grid, field, path) >= options.clearance_m;
  }

  PlanResult finish(std::vector<Point2> points, PlanStatus status) const {
    PlanResult r;
    r.status = status;
    r.waypoints = std::move(points);
    r.length_m = pathLength(r.waypoints);
    r.min_clearance_m = pathClearanceOnCells(grid, field, r.waypoints);
    return r;
  }

  PlanResult planOmpl(Point2 from, Point2 to) {
    ob::ScopedState<ob::RealVectorStateSpace> start(setup->getStateSpace()), goal(start);
    start[0] = from.x, start[1] = from.y;
    goal[0] = to.x, goal[1] = to.y;
    query_from = from;
    query_to = to;
    setup->clear();
    setup->setStartAndGoalStates(start, goal);
    const ob::PlannerStatus solved = setup->solve(options.time_limit_s);
    if (solved != ob::PlannerStatus::EXACT_SOLUTION) return finish({}, PlanStatus::kNoPath);
    og::PathGeometric path = setup->getSolutionPath();
    const std::vector<Point2> raw = toPoints(path);
    og::PathSimplifier simplifier(setup->getSpaceInformation());
    if (options.simplify) {
      // Until nothing shortens (a few rounds; RRT-Connect's raw paths zig-zag a lot).
      for (int round = 0; round < 5; ++round) {
        const bool a = simplifier.reduceVertices(path, 0, 0, 0.33);
        const bool b = simplifier.shortcutPath(path, 0, 0, 0.33, 0.005);
        if (!a && !b) break;
      }
      simplifier.collapseCloseVertices(path);
    }
    const std::vector<Point2> simplified = toPoints(path);
    if (options.smooth) {
      simplifier.smoothBSpline(path, 3);
      std::vector<Point2> smoothed = toPoints(path);
      // Kept only if the exact check on the cells agrees.
      if (keepsClearance(smoothed)) return finish(std::move(smoothed), PlanStatus::kOk);
    }
    if (keepsClearance(simplified)) return finish(simplified, PlanStatus::kOk);
    if (keepsClearance(raw)) return finish(raw, PlanStatus::kOk);
    return finish({}, PlanStatus::kNoPath);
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
  const std::vector<Point2> straight{from, to};
  if (m.options.kind == PlannerKind::kStraight) {
    PlanResult r = m.finish(straight, PlanStatus::kOk);
    if (r.min_clearance_m < m.options.clearance_m) r.status = PlanStatus::kStraightBlocked;
    return r;
  }
  if (!std::isfinite(from.x) || !std::isfinite(from.y) || !m.valid(from))
    return m.finish({}, PlanStatus::kInvalidStart);
  if (!std::isfinite(to.x) || !std::isfinite(to.y) || !m.valid(to))
    return m.finish({}, PlanStatus::kInvalidGoal);
  if (m.keepsClearance(straight)) return m.finish(straight, PlanStatus::kOk);
  return m.planOmpl(from, to);
}

}  // namespace marblebot
