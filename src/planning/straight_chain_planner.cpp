// Chains of clear straight segments. See include/marblebot/planning/straight_chain_planner.h.
#include "marblebot/planning/straight_chain_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/map/raster.h"
#include "marblebot/rooms/decomposition.h"

namespace marblebot {

StraightChainPlanner::StraightChainPlanner(const OccupancyGrid& grid, const DistanceField& field,
                                           std::vector<Point2> vertices, double clearance_m)
    : grid_(grid), field_(field), vertices_(std::move(vertices)), clearance_m_(clearance_m) {
  if (!(clearance_m > 0 && clearance_m <= 10)) {
    std::ostringstream s;
    s << "straight-chain planner clearance " << clearance_m << " m: expected (0, 10]";
    throw InputError(s.str());
  }
  const std::size_t n = vertices_.size();
  sees_.assign(n * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      sees_[i * n + j] = sees_[j * n + i] = clear(vertices_[i], vertices_[j]);
}

bool StraightChainPlanner::clear(Point2 a, Point2 b) const {
  return segmentClearanceBound(grid_, field_, a, b, clearance_m_) >= clearance_m_;
}

PlanResult StraightChainPlanner::plan(Point2 from, Point2 to) const {
  auto valid = [&](Point2 p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && field_.atWorld(p) >= clearance_m_;
  };
  auto failed = [](PlanStatus status) {
    PlanResult r;
    r.status = status;
    return r;
  };
  if (!valid(from)) return failed(PlanStatus::kInvalidStart);
  if (!valid(to)) return failed(PlanStatus::kInvalidGoal);
  std::vector<Point2> chain{from, to};
  if (pathClearanceBound(grid_, field_, chain) < clearance_m_) {
    // Dijkstra on the visibility graph: vertices 0..n-1, then the source and the target.
    const std::size_t n = vertices_.size(), source = n, target = n + 1, none = n + 2;
    auto position = [&](std::size_t i) { return i < n ? vertices_[i] : i == source ? from : to; };
    std::vector<char> sees_from(n), sees_to(n);
    for (std::size_t i = 0; i < n; ++i) {
      sees_from[i] = clear(from, vertices_[i]);
      sees_to[i] = clear(vertices_[i], to);
    }
    auto linked = [&](std::size_t a, std::size_t b) -> bool {
      if (a == source) return b == target ? false : sees_from[b];
      if (b == target) return sees_to[a];
      return sees_[a * n + b];
    };
    std::vector<double> cost(n + 2, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> previous(n + 2, none);
    std::vector<bool> done(n + 2, false);
    cost[source] = 0.0;
    for (;;) {
      std::size_t u = none;
      for (std::size_t i = 0; i < n + 2; ++i)
        if (!done[i] && std::isfinite(cost[i]) && (u == none || cost[i] < cost[u])) u = i;
      if (u == none || u == target) break;
      done[u] = true;
      for (std::size_t v = 0; v < n + 2; ++v) {
        if (v == source || done[v] || v == u || !linked(u, v)) continue;
        const double c = cost[u] + distance(position(u), position(v));
        if (c < cost[v]) cost[v] = c, previous[v] = u;
      }
    }
    if (!std::isfinite(cost[target])) return failed(PlanStatus::kNoPath);
    chain.clear();
    for (std::size_t v = target; v != none; v = previous[v]) chain.push_back(position(v));
    std::reverse(chain.begin(), chain.end());
  }
  PlanResult result;
  result.status = PlanStatus::kOk;
  result.length_m = pathLength(chain);
  result.min_clearance_m = pathClearanceBound(grid_, field_, chain);
  result.waypoints = std::move(chain);
  return result;
}

}  // namespace marblebot
