// Route ordering: greedy (seed section 2.2), tsp (nearest neighbour + 2-opt + Or-opt,
// multi-start), Held-Karp, and the geodesic distances they run on. See route.h for sources.
#include "marblebot/rooms/route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEpsilon = 1e-9;

// The 16 moves of the geodesic grid: (1,0), (1,1), (2,1) and their mirror images.
struct Move {
  int dc, dr;
  double length;  ///< in cells
};
constexpr double kKnight = 2.23606797749979;  // sqrt(5)
constexpr Move kMoves[] = {{1, 0, 1.0},     {-1, 0, 1.0},     {0, 1, 1.0},      {0, -1, 1.0},
                           {1, 1, M_SQRT2}, {1, -1, M_SQRT2}, {-1, 1, M_SQRT2}, {-1, -1, M_SQRT2},
                           {2, 1, kKnight}, {2, -1, kKnight}, {-2, 1, kKnight}, {-2, -1, kKnight},
                           {1, 2, kKnight}, {1, -2, kKnight}, {-1, 2, kKnight}, {-1, -2, kKnight}};

double euclid(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// ---------------------------------------------------------------------------------------------
// Tours: vectors of problem indices starting with 0 (the start), open at the end.

double tourLength(const RouteProblem& p, const std::vector<int>& tour) {
  double length = 0.0;
  for (std::size_t i = 1; i < tour.size(); ++i) length += p.d(tour[i - 1], tour[i]);
  return length;
}

/// Nearest neighbour from the start; with `choices` > 1 each step takes one of the `choices`
/// nearest unvisited points at random (for restarts).
std::vector<int> nearestNeighbourTour(const RouteProblem& p, const std::vector<int>& points,
                                      int choices, RandomStream& rng) {
  std::vector<int> tour{0};
  std::vector<int> left = points;
  while (!left.empty()) {
    const int current = tour.back();
    std::stable_sort(left.begin(), left.end(),
                     [&](int a, int b) { return p.d(current, a) < p.d(current, b); });
    const std::size_t k = std::min<std::size_t>(left.size(), std::max(1, choices));
    const std::size_t pick = k > 1 ? rng.uniformIndex(k) : 0;
    tour.push_back(left[pick]);
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(pick));
  }
  return tour;
}

/// One improving 2-opt move (segment reversal) if any; first improvement.
bool twoOptPass(const RouteProblem& p, std::vector<int>& t) {
  const int n = static_cast<int>(t.size());
  bool improved = false;
  for (int i = 1; i < n - 1; ++i)
    for (int j = i + 1; j < n; ++j) {
      double delta = p.d(t[i - 1], t[j]) - p.d(t[i - 1], t[i]);
      if (j + 1 < n) delta += p.d(t[i], t[j + 1]) - p.d(t[j], t[j + 1]);
      if (delta < -kEpsilon) {
        std::reverse(t.begin() + i, t.begin() + j + 1);
        improved = true;
      }
    }
  return improved;
}

/// Or-opt: moves a segment of 1..3 points elsewhere, either way round; first improvement.
bool orOptPass(const RouteProblem& p, std::vector<int>& t) {
  const int n = static_cast<int>(t.size());
  for (int length = 1; length <= 3; ++length)
    for (int i = 1; i + length - 1 < n; ++i) {
      const int last_index = i + length - 1;
      const int prev = t[i - 1], first = t[i], last = t[last_index];
      const bool has_next = last_index + 1 < n;
      const double removal =
          p.d(prev, first) +
          (has_next ? p.d(last, t[last_index + 1]) - p.d(prev, t[last_index + 1]) : 0.0);
      for (int q = 0; q < n; ++q) {
        if (q >= i - 1 && q <= last_index) continue;  // inside, or the same place
        const int a = t[q];
        const bool has_b = q + 1 < n;
        const int b = has_b ? t[q + 1] : -1;
        const double forward = p.d(a, first) + (has_b ? p.d(last, b) - p.d(a, b) : 0.0);
        const double backward = p.d(a, last) + (has_b ? p.d(first, b) - p.d(a, b) : 0.0);
        const double best = std::min(forward, backward);
        if (best - removal < -kEpsilon) {
          std::vector<int> segment(t.begin() + i, t.begin() + last_index + 1);
          if (backward < forward) std::reverse(segment.begin(), segment.end());
          std::vector<int> rest;
          rest.reserve(n);
          for (int k = 0; k < n; ++k) {
            if (k >= i && k <= last_index) continue;
            rest.push_back(t[k]);
            if (k == q) rest.insert(rest.end(), segment.begin(), segment.end());
          }
          t = std::move(rest);
          return true;
        }
      }
    }
  return false;
}

void localSearch(const RouteProblem& p, std::vector<int>& tour) {
  for (int guard = 0; guard < 10000; ++guard) {
    const bool a = twoOptPass(p, tour);
    const bool b = orOptPass(p, tour);
    if (!a && !b) return;
  }
}

/// Double bridge on an open tour: A B C D -> A C B D (cuts in [1, n)).
std::vector<int> doubleBridge(const std::vector<int>& t, RandomStream& rng) {
  const int n = static_cast<int>(t.size());
  if (n < 5) return t;
  std::vector<int> cuts{1 + static_cast<int>(rng.uniformIndex(n - 1)),
                        1 + static_cast<int>(rng.uniformIndex(n - 1)),
                        1 + static_cast<int>(rng.uniformIndex(n - 1))};
  std::sort(cuts.begin(), cuts.end());
  std::vector<int> out(t.begin(), t.begin() + cuts[0]);
  out.insert(out.end(), t.begin() + cuts[1], t.begin() + cuts[2]);
  out.insert(out.end(), t.begin() + cuts[0], t.begin() + cuts[1]);
  out.insert(out.end(), t.begin() + cuts[2], t.end());
  return out;
}

/// Problem indices of the nodes reachable from the start, and the ids of the others.
void splitReachable(const RouteProblem& p, std::vector<int>& reachable, std::vector<int>& others) {
  for (int i = 1; i < p.size(); ++i) (std::isfinite(p.d(0, i)) ? reachable : others).push_back(i);
}

Route makeRoute(const RouteProblem& p, RouteStrategy strategy, const std::vector<int>& tour,
                const std::vector<int>& unreachable) {
  Route route;
  route.strategy = strategy;
  for (std::size_t i = 1; i < tour.size(); ++i) route.order.push_back(tour[i] - 1);
  route.length_m = tourLength(p, tour);
  for (int u : unreachable) route.unreachable.push_back(u - 1);
  if (!unreachable.empty()) {
    route.status = RouteStatus::kPartial;
    std::ostringstream s;
    s << unreachable.size() << " node(s) unreachable from the start, left out:";
    for (int u : unreachable) s << " " << u - 1;
    route.message = s.str();
  }
  return route;
}

std::vector<int> tspTour(const RouteProblem& p, const std::vector<int>& points, int restarts,
                         RandomStream& rng) {
  std::vector<int> best;
  double best_length = kInf;
  for (int r = 0; r < restarts; ++r) {
    std::vector<int> tour = nearestNeighbourTour(p, points, r == 0 ? 1 : 3, rng);
    localSearch(p, tour);
    const double length = tourLength(p, tour);
    if (length < best_length - kEpsilon) best_length = length, best = tour;
  }
  // As many double-bridge kicks of the best tour, each followed by local search (iterated
  // local search): escapes the 2-opt / Or-opt local optima that restarts alone keep hitting.
  for (int k = 0; k < restarts && best.size() >= 5; ++k) {
    std::vector<int> tour = doubleBridge(best, rng);
    localSearch(p, tour);
    const double length = tourLength(p, tour);
    if (length < best_length - kEpsilon) best_length = length, best = tour;
  }
  return best;
}

/// Seed section 2.2: from the current node, the closest (straight-line) unvisited node that is
/// reachable without collision (straight segment with clearance); if none, back through the
/// route from the newest node for one that has such a node. As a last resort (the seed would
/// be stuck) the geodesically nearest unvisited node.
std::vector<int> greedyTour(const RouteProblem& p, const std::vector<int>& points, bool& stuck) {
  std::vector<int> tour{0};
  std::vector<std::uint8_t> visited(p.size(), 1);
  for (int i : points) visited[i] = 0;
  auto closestVisible = [&](int from) {
    int best = -1;
    double best_d = kInf;
    for (int j : points)
      if (!visited[j] && p.sees(from, j)) {
        const double d = euclid(p.points[from], p.points[j]);
        if (d < best_d) best_d = d, best = j;
      }
    return best;
  };
  stuck = false;
  for (std::size_t step = 0; step < points.size(); ++step) {
    int next = -1;
    for (auto r = tour.rbegin(); r != tour.rend() && next < 0; ++r) next = closestVisible(*r);
    if (next < 0) {
      stuck = true;
      double best_d = kInf;
      for (int j : points)
        if (!visited[j] && p.d(tour.back(), j) < best_d) best_d = p.d(tour.back(), j), next = j;
    }
    visited[next] = 1;
    tour.push_back(next);
  }
  return tour;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Geodesic grid.

GeodesicGrid::GeodesicGrid(const OccupancyGrid& grid, const DistanceField& field,
                           double clearance_m, double cell_m)
    : cell_m_(cell_m), origin_(grid.origin()) {
  MB_ASSERT(cell_m > 0, "geodesic cell must be > 0");
  cols_ = std::max(1, static_cast<int>(std::ceil(grid.widthMetres() / cell_m)));
  rows_ = std::max(1, static_cast<int>(std::ceil(grid.heightMetres() / cell_m)));
  top_y_ = origin_.y + grid.heightMetres();
  passable_.assign(static_cast<std::size_t>(cols_) * rows_, 0);
  // A coarse cell is passable when any fine cell in it is a place the robot fits: such places
  // on the two sides of a wall are >= 2 * clearance apart, more than a coarse cell.
  for (int r = 0; r < grid.rows(); ++r)
    for (int c = 0; c < grid.cols(); ++c)
      if (field.at({c, r}) >= clearance_m) {
        const int i = coarseIndex(grid.cellCentre({c, r}));
        if (i >= 0) passable_[i] = 1;
      }
  // Allowed moves, once: no corner cutting, so the cells a straight move passes through must
  // be passable too.
  auto ok = [&](int c, int r) {
    return c >= 0 && r >= 0 && c < cols_ && r < rows_ && passable_[r * cols_ + c];
  };
  moves_.assign(passable_.size(), 0);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      if (!passable_[r * cols_ + c]) continue;
      std::uint16_t bits = 0;
      for (int k = 0; k < 16; ++k) {
        const Move& m = kMoves[k];
        if (!ok(c + m.dc, r + m.dr)) continue;
        const int sc = m.dc > 0 ? 1 : (m.dc < 0 ? -1 : 0), sr = m.dr > 0 ? 1 : (m.dr < 0 ? -1 : 0);
        if (std::abs(m.dc) == 1 && std::abs(m.dr) == 1 && !(ok(c + sc, r) && ok(c, r + sr)))
          continue;
        if (std::abs(m.dc) == 2 && !(ok(c + sc, r) && ok(c + sc, r + sr))) continue;
        if (std::abs(m.dr) == 2 && !(ok(c, r + sr) && ok(c + sc, r + sr))) continue;
        bits |= static_cast<std::uint16_t>(1u << k);
      }
      moves_[r * cols_ + c] = bits;
    }
}

int GeodesicGrid::coarseIndex(Point2 p) const {
  const int c = static_cast<int>(std::floor((p.x - origin_.x) / cell_m_));
  const int r = static_cast<int>(std::floor((top_y_ - p.y) / cell_m_));
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return -1;
  return r * cols_ + c;
}

std::vector<double> GeodesicGrid::distancesFrom(Point2 source,
                                                const std::vector<Point2>& targets) const {
  std::vector<double> out(targets.size(), kInf);
  const int s = coarseIndex(source);
  if (s < 0 || !passable_[s]) return out;
  std::vector<int> target_cell(targets.size());
  std::vector<std::uint8_t> wanted(passable_.size(), 0);
  std::size_t remaining = 0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    target_cell[t] = coarseIndex(targets[t]);
    if (target_cell[t] >= 0 && passable_[target_cell[t]] && !wanted[target_cell[t]])
      wanted[target_cell[t]] = 1, ++remaining;
  }
  // Dial's bucket queue, buckets one cell wide: every move is at least one cell long, so no
  // point in the bucket being settled can improve another in it, and the result is exact.
  std::vector<double> dist(passable_.size(), kInf);  // in cells
  std::vector<std::uint8_t> settled(passable_.size(), 0);
  constexpr int kBuckets = 4;  // > the longest move (sqrt(5) cells) + 1
  std::vector<int> buckets[kBuckets];
  std::vector<int> current;
  std::size_t pending = 1;
  dist[s] = 0.0;
  buckets[0].push_back(s);
  for (long b = 0; pending > 0 && remaining > 0; ++b) {
    current.clear();
    std::swap(current, buckets[b % kBuckets]);
    pending -= current.size();
    for (int i : current) {
      if (settled[i] || static_cast<long>(dist[i]) != b) continue;
      settled[i] = 1;
      if (wanted[i]) wanted[i] = 0, --remaining;
      const int c = i % cols_, r = i / cols_;
      const std::uint16_t allowed = moves_[i];
      for (int k = 0; k < 16; ++k) {
        if (!(allowed >> k & 1)) continue;
        const int j = (r + kMoves[k].dr) * cols_ + c + kMoves[k].dc;
        const double nd = dist[i] + kMoves[k].length;
        if (nd < dist[j]) {
          dist[j] = nd;
          buckets[static_cast<long>(nd) % kBuckets].push_back(j);
          ++pending;
        }
      }
    }
  }
  for (double& d : dist) d *= cell_m_;
  for (std::size_t t = 0; t < targets.size(); ++t)
    if (target_cell[t] >= 0) out[t] = dist[target_cell[t]];
  return out;
}

// ---------------------------------------------------------------------------------------------

RouteStrategy parseRouteStrategy(const std::string& text, const std::string& flag) {
  if (text == "greedy") return RouteStrategy::kGreedy;
  if (text == "tsp") return RouteStrategy::kTsp;
  throw InputError(flag + " " + text + ": expected tsp or greedy");
}

std::string routeStrategyName(RouteStrategy strategy) {
  return strategy == RouteStrategy::kGreedy ? "greedy" : "tsp";
}

void RouteOptions::validate() const {
  std::ostringstream s;
  if (!(clearance_m > 0 && clearance_m <= 10))
    s << "route clearance " << clearance_m << " m: expected (0, 10]";
  else if (!(geodesic_cell_m > 0 && geodesic_cell_m <= 2))
    s << "rooms.geodesic_cell_m = " << geodesic_cell_m << ": expected (0, 2]";
  else if (tsp_restarts < 1 || tsp_restarts > 10000)
    s << "rooms.tsp_restarts = " << tsp_restarts << ": expected [1, 10000]";
  if (!s.str().empty()) throw InputError(s.str());
}

RouteOptions routeOptionsFromConfig(const RobotConfig& robot, const RoomsConfig& rooms) {
  RouteOptions o;
  o.clearance_m = robot.radius_m + rooms.clearance_margin_m;
  o.geodesic_cell_m = rooms.geodesic_cell_m;
  o.tsp_restarts = rooms.tsp_restarts;
  return o;
}

RouteOptions routeOptionsFromConfig(const Config& config) {
  return routeOptionsFromConfig(config.robot, config.rooms);
}

RouteProblem makeRouteProblem(const OccupancyGrid& grid, const DistanceField& field,
                              const RoomDecomposition& rooms, Point2 start,
                              const RouteOptions& options) {
  options.validate();
  RouteProblem p;
  p.points.push_back(start);
  for (const RoomNode& n : rooms.nodes) p.points.push_back(n.position);
  const int n = p.size();
  p.distance.assign(static_cast<std::size_t>(n) * n, kInf);
  p.line_of_sight.assign(static_cast<std::size_t>(n) * n, 0);
  const GeodesicGrid geodesic(grid, field, options.clearance_m, options.geodesic_cell_m);
  for (int i = 0; i < n; ++i) {
    // Only the points after i: distances are symmetric.
    const std::vector<Point2> later(p.points.begin() + i, p.points.end());
    const std::vector<double> d = geodesic.distancesFrom(p.points[i], later);
    for (int k = 0; k < static_cast<int>(later.size()); ++k) {
      const int j = i + k;
      p.distance[static_cast<std::size_t>(i) * n + j] =
          p.distance[static_cast<std::size_t>(j) * n + i] = d[k];
      const bool clear =
          i == j || segmentKeepsClearance(field, p.points[i], p.points[j], grid.resolution() / 4,
                                          options.clearance_m);
      p.line_of_sight[static_cast<std::size_t>(i) * n + j] =
          p.line_of_sight[static_cast<std::size_t>(j) * n + i] = clear;
    }
  }
  return p;
}

RouteProblem makeRouteProblem(std::vector<Point2> points, std::vector<double> distance) {
  RouteProblem p;
  p.points = std::move(points);
  MB_ASSERT(distance.size() == p.points.size() * p.points.size(), "distance matrix size");
  p.distance = std::move(distance);
  p.line_of_sight.assign(p.distance.size(), 1);
  return p;
}

double openTourLength(const RouteProblem& problem, const std::vector<int>& order) {
  std::vector<int> tour{0};
  for (int id : order) tour.push_back(id + 1);
  return tourLength(problem, tour);
}

Route planRoute(const RouteProblem& problem, RouteStrategy strategy, const RouteOptions& options,
                RandomStream& rng) {
  options.validate();
  std::vector<int> points, unreachable;
  splitReachable(problem, points, unreachable);
  if (strategy == RouteStrategy::kTsp)
    return makeRoute(problem, strategy, tspTour(problem, points, options.tsp_restarts, rng),
                     unreachable);
  bool stuck = false;
  Route route = makeRoute(problem, strategy, greedyTour(problem, points, stuck), unreachable);
  if (stuck) {
    if (!route.message.empty()) route.message += "; ";
    route.message +=
        "greedy: no unvisited node in line of sight of the route, took the nearest by path";
  }
  return route;
}

std::optional<Route> solveHeldKarp(const RouteProblem& problem) {
  std::vector<int> points, unreachable;
  splitReachable(problem, points, unreachable);
  const int m = static_cast<int>(points.size());
  if (m > 13 || !unreachable.empty()) return std::nullopt;
  if (m == 0) return makeRoute(problem, RouteStrategy::kTsp, {0}, {});
  const std::size_t states = std::size_t{1} << m;
  std::vector<double> cost(states * m, kInf);
  std::vector<int> parent(states * m, -1);
  for (int j = 0; j < m; ++j) cost[(std::size_t{1} << j) * m + j] = problem.d(0, points[j]);
  for (std::size_t mask = 1; mask < states; ++mask)
    for (int j = 0; j < m; ++j) {
      const double here = cost[mask * m + j];
      if (!(mask >> j & 1) || !std::isfinite(here)) continue;
      for (int k = 0; k < m; ++k) {
        if (mask >> k & 1) continue;
        const std::size_t next = mask | (std::size_t{1} << k);
        const double c = here + problem.d(points[j], points[k]);
        if (c < cost[next * m + k]) cost[next * m + k] = c, parent[next * m + k] = j;
      }
    }
  const std::size_t full = states - 1;
  int end = 0;
  for (int j = 1; j < m; ++j)
    if (cost[full * m + j] < cost[full * m + end]) end = j;
  std::vector<int> reversed;
  std::size_t mask = full;
  for (int j = end; j >= 0;) {
    reversed.push_back(points[j]);
    const int prev = parent[mask * m + j];
    mask &= ~(std::size_t{1} << j);
    j = prev;
  }
  std::vector<int> tour{0};
  tour.insert(tour.end(), reversed.rbegin(), reversed.rend());
  return makeRoute(problem, RouteStrategy::kTsp, tour, {});
}

Route bestKnownRoute(const RouteProblem& problem, int iterations, RandomStream& rng) {
  std::vector<int> points, unreachable;
  splitReachable(problem, points, unreachable);
  std::vector<int> best = tspTour(problem, points, 8, rng);
  double best_length = tourLength(problem, best);
  for (int it = 0; it < iterations; ++it) {
    std::vector<int> tour =
        it % 10 == 9 ? nearestNeighbourTour(problem, points, 4, rng) : doubleBridge(best, rng);
    localSearch(problem, tour);
    const double length = tourLength(problem, tour);
    if (length < best_length - kEpsilon) best_length = length, best = tour;
  }
  return makeRoute(problem, RouteStrategy::kTsp, best, unreachable);
}

}  // namespace marblebot
