#include "marblebot/runner/oracle_tour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "marblebot/core/random.h"
#include "marblebot/rooms/route.h"

namespace marblebot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The places within touch_m of marble m where the robot fits (a lattice of half cells, the
// marble's own place first when it fits there), nearest first.
std::vector<Point2> touchPoints(const OccupancyGrid& grid, const DistanceField& field, Point2 m,
                                double clearance_m, double touch_m) {
  const double step = 0.5 * grid.resolution();
  const int n = static_cast<int>(std::ceil(touch_m / step));
  std::vector<std::pair<double, Point2>> found;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Point2 p{m.x + i * step, m.y + j * step};
      const double d = distance(p, m);
      if (d <= touch_m && grid.contains(grid.worldToCell(p)) && field.atWorld(p) >= clearance_m)
        found.push_back({d, p});
    }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Point2> points;
  for (const auto& [d, p] : found) points.push_back(p);
  return points;
}

// With the order fixed, each marble's visit moves to the touching place that shortens the
// straight legs to its neighbours most, sweep after sweep until none moves (at most 10; the
// lengths are then geodesic).
void refineTouchPlaces(const std::vector<std::vector<Point2>>& candidates, Point2 start,
                       const std::vector<int>& order, std::vector<Point2>& chosen) {
  for (int sweep = 0; sweep < 10; ++sweep) {
    bool moved = false;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Point2 before = k == 0 ? start : chosen[order[k - 1]];
      const bool last = k + 1 == order.size();
      const Point2 after = last ? Point2{} : chosen[order[k + 1]];
      const Point2 was = chosen[order[k]];
      double best = distance(before, was) + (last ? 0.0 : distance(was, after));
      for (const Point2& c : candidates[order[k]]) {
        const double cost = distance(before, c) + (last ? 0.0 : distance(c, after));
        if (cost < best - 1e-12) best = cost, chosen[order[k]] = c, moved = true;
      }
    }
    if (!moved) return;
  }
}

}  // namespace

OracleTour oracleTour(const OccupancyGrid& grid, const DistanceField& field, Point2 start,
                      const std::vector<Point2>& marbles, double clearance_m, double touch_m,
                      double geodesic_cell_m, std::uint64_t seed) {
  OracleTour tour;
  const GeodesicGrid geodesic(grid, field, clearance_m, geodesic_cell_m);
  // Each reachable marble's touching places; the nearest to its centre stands for it while
  // the order is chosen.
  std::vector<std::vector<Point2>> candidates;
  std::vector<Point2> points{start};
  for (const Point2& m : marbles) {
    std::vector<Point2> places = touchPoints(grid, field, m, clearance_m, touch_m);
    if (places.empty() || !std::isfinite(geodesic.distancesFrom(start, {places[0]})[0])) {
      ++tour.unreachable;
      continue;
    }
    points.push_back(places[0]);
    candidates.push_back(std::move(places));
  }
  tour.marbles = static_cast<int>(candidates.size());
  if (tour.marbles == 0) return tour;
  const std::size_t n = points.size();
  std::vector<double> d(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> from = geodesic.distancesFrom(points[i], points);
    for (std::size_t j = 0; j < n; ++j) d[i * n + j] = from[j];
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j)
      d[i * n + j] = d[j * n + i] = std::min(d[i * n + j], d[j * n + i]);
  const RouteProblem problem = makeRouteProblem(points, d);
  std::optional<Route> route = solveHeldKarp(problem);
  if (!route) {
    RandomStream random(seed, "oracle");
    route = bestKnownRoute(problem, 2000, random);
  }
  std::vector<Point2> chosen(points.begin() + 1, points.end());
  refineTouchPlaces(candidates, start, route->order, chosen);
  // Measured on geodesics; a leg between moved places that the lattice cannot join (not seen
  // on any map so far) counts as the leg between the places the order was chosen on.
  Point2 here = start;
  std::size_t here_index = 0;
  for (int id : route->order) {
    const std::size_t index = static_cast<std::size_t>(id) + 1;
    const double leg = geodesic.distancesFrom(here, {chosen[id]})[0];
    tour.length_m += std::isfinite(leg) ? leg : d[here_index * n + index];
    here = chosen[id];
    here_index = index;
  }
  return tour;
}

std::vector<std::pair<std::string, double>> efficiencyFigures(
    const OracleTour& oracle, double oracle_speed_m_s, double driven_m, double sim_time_s,
    const std::vector<MarbleRecord>& marbles) {
  std::vector<double> collected_at;
  for (const MarbleRecord& m : marbles)
    if (m.collected) collected_at.push_back(m.collected_at_s);
  std::sort(collected_at.begin(), collected_at.end());
  const bool success = !marbles.empty() && collected_at.size() == marbles.size();
  const double oracle_time_s = oracle.length_m / oracle_speed_m_s;
  const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : kNaN; };
  const double spl = success && oracle.length_m > 0.0
                         ? oracle.length_m / std::max(driven_m, oracle.length_m)
                         : 0.0;
  const auto at = [&](double share) {
    if (collected_at.empty()) return kNaN;
    const auto k = static_cast<std::size_t>(std::lround(share * (collected_at.size() - 1)));
    return collected_at[k];
  };
  return {{"oracle_tour_m", oracle.length_m},
          {"oracle_time_s", oracle_time_s},
          {"oracle_marbles", static_cast<double>(oracle.marbles)},
          {"oracle_unreachable_marbles", static_cast<double>(oracle.unreachable)},
          {"distance_over_oracle", ratio(driven_m, oracle.length_m)},
          {"time_over_oracle", ratio(sim_time_s, oracle_time_s)},
          {"spl", spl},
          {"first_marble_s", at(0.0)},
          {"median_marble_s", at(0.5)},
          {"last_marble_s", at(1.0)}};
}

}  // namespace marblebot
