// Route ordering: Held-Karp against brute force over all permutations; tsp against Held-Karp
// (<= 13 nodes) and against a long iterated local search on bigworld; greedy on hand cases;
// geodesic distances against hand geometry; unreachable nodes.
#include "marblebot/rooms/route.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string mapPath(const std::string& name) {
  return std::string(MARBLEBOT_SOURCE_DIR) + "/maps/" + name;
}

/// Random points in a 20 x 20 m square, Euclidean distances (index 0 is the start).
RouteProblem randomProblem(int nodes, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 20.0);
  std::vector<Point2> points(nodes + 1);
  for (Point2& p : points) p = {u(gen), u(gen)};
  std::vector<double> d(points.size() * points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j)
      d[i * points.size() + j] = std::hypot(points[i].x - points[j].x, points[i].y - points[j].y);
  return makeRouteProblem(points, d);
}

double bruteForce(const RouteProblem& p) {
  std::vector<int> order(p.size() - 1);
  std::iota(order.begin(), order.end(), 0);
  double best = kInf;
  do best = std::min(best, openTourLength(p, order));
  while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(HeldKarp, EqualsBruteForce) {
  for (int n = 1; n <= 8; ++n)
    for (std::uint32_t seed = 0; seed < 5; ++seed) {
      const RouteProblem p = randomProblem(n, seed * 31 + n);
      const auto exact = solveHeldKarp(p);
      ASSERT_TRUE(exact);
      EXPECT_NEAR(exact->length_m, bruteForce(p), 1e-9) << n << " nodes, seed " << seed;
      EXPECT_NEAR(openTourLength(p, exact->order), exact->length_m, 1e-9);
    }
  EXPECT_FALSE(solveHeldKarp(randomProblem(14, 1)));
}

TEST(Tsp, EqualsHeldKarpUpToThirteenNodes) {
  RouteOptions options;
  int equal = 0, total = 0;
  for (int n = 3; n <= 13; ++n)
    for (std::uint32_t seed = 0; seed < 6; ++seed) {
      const RouteProblem p = randomProblem(n, 1000 + seed * 17 + n);
      RandomStream rng(seed);
      const Route tsp = planRoute(p, RouteStrategy::kTsp, options, rng);
      const double exact = solveHeldKarp(p)->length_m;
      EXPECT_GE(tsp.length_m, exact - 1e-9);
      EXPECT_NEAR(tsp.length_m, exact, 1e-6) << n << " nodes, seed " << seed;
      equal += std::abs(tsp.length_m - exact) < 1e-6;
      ++total;
      // A permutation of every node.
      std::vector<int> order = tsp.order;
      std::sort(order.begin(), order.end());
      for (int i = 0; i < n; ++i) EXPECT_EQ(order[i], i);
    }
  std::cout << "tsp == Held-Karp on " << equal << "/" << total << " random instances\n";
}

TEST(Greedy, VisitsCollinearPointsInOrder) {
  const RouteProblem p = randomProblem(0, 0);  // just to get the type; build by hand below
  std::vector<Point2> pts{{0, 0}, {3, 0}, {1, 0}, {2, 0}};
  std::vector<double> d(16);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) d[i * 4 + j] = std::abs(pts[i].x - pts[j].x);
  RandomStream rng(1);
  const Route g = planRoute(makeRouteProblem(pts, d), RouteStrategy::kGreedy, {}, rng);
  EXPECT_EQ(g.order, (std::vector<int>{1, 2, 0}));  // node ids: x = 1, 2, 3
  EXPECT_DOUBLE_EQ(g.length_m, 3.0);
}

TEST(Route, UnreachableNodesAreLeftOutAndReported) {
  RouteProblem p = randomProblem(4, 3);
  for (int i = 0; i < p.size(); ++i)
    if (i != 2) p.distance[i * p.size() + 2] = p.distance[2 * p.size() + i] = kInf;
  RandomStream rng(1);
  for (RouteStrategy s : {RouteStrategy::kTsp, RouteStrategy::kGreedy}) {
    const Route r = planRoute(p, s, {}, rng);
    EXPECT_EQ(r.status, RouteStatus::kPartial);
    EXPECT_EQ(r.unreachable, (std::vector<int>{1}));
    EXPECT_EQ(r.order.size(), 3u);
    EXPECT_TRUE(std::isfinite(r.length_m));
  }
}

TEST(Geodesic, MatchesHandGeometry) {
  // 10 x 6 m box, 0.05 m cells, with a wall at x = 5 m open only for y in [4.5, 5.5] m.
  OccupancyGrid g(200, 120, 0.05, {0, 0});
  for (int r = 0; r < 120; ++r)
    for (int c = 0; c < 200; ++c) {
      const double y = g.cellCentre({c, r}).y;
      const bool border = r == 0 || c == 0 || r == 119 || c == 199;
      const bool wall = (c == 100 || c == 101) && !(y > 4.5 && y < 5.5);
      if (border || wall) g.set({c, r}, CellState::kOccupied);
    }
  const DistanceField field(g);
  const GeodesicGrid geo(g, field, 0.3, 0.2);
  // Same side: straight line.
  const double same = geo.distancesFrom({1.0, 1.0}, {{4.0, 3.0}})[0];
  EXPECT_GE(same, std::hypot(3.0, 2.0) - 0.3);
  EXPECT_LE(same, std::hypot(3.0, 2.0) * 1.04 + 0.3);
  // Through the gap: at least the two straight segments via the gap's centre (5, 5) (minus the
  // slack of the gap's 1 m width), at most 4% longer plus a cell.
  const Point2 a{2.0, 1.0}, b{8.0, 1.0};
  const double via_gap = 2 * std::hypot(3.0, 4.0);
  const double through = geo.distancesFrom(a, {b})[0];
  EXPECT_GE(through, 2 * std::hypot(3.0 - 0.2, 3.5 - 0.2) - 0.3);
  EXPECT_LE(through, via_gap * 1.04 + 0.3);
  // Into a wall: unreachable.
  EXPECT_EQ(geo.distancesFrom(a, {{5.0, 1.0}})[0], kInf);
}

TEST(Tsp, WithinThreePercentOfBestKnownOnBigworld) {
  const LoadedMap map = loadMap(mapPath("bigworld.yaml"));
  const DistanceField field(map.grid);
  const RoomsOptions rooms_options;
  const RoomDecomposition rooms =
      decomposeRooms(map.grid, field, rooms_options, Point2{map.start_pose->x, map.start_pose->y});
  RouteOptions options;
  options.clearance_m = rooms_options.clearance();
  RandomStream starts(7);
  int within5 = 0;
  const int runs = 4;
  for (int k = 0; k < runs; ++k) {
    // A random node position as the start, nudged so it is not exactly a node.
    const Point2 start = rooms.nodes[starts.uniformIndex(rooms.nodes.size())].position;
    const RouteProblem p = makeRouteProblem(map.grid, field, rooms, start, options);
    RandomStream rng(k);
    const Route tsp = planRoute(p, RouteStrategy::kTsp, options, rng);
    const Route greedy = planRoute(p, RouteStrategy::kGreedy, options, rng);
    RandomStream ref_rng(100 + k);
    const Route best = bestKnownRoute(p, 100, ref_rng);
    const double reference = std::min({best.length_m, tsp.length_m, greedy.length_m});
    std::cout << "start " << k << ": tsp " << tsp.length_m << " greedy " << greedy.length_m
              << " best " << reference << "\n";
    EXPECT_LE(tsp.length_m, 1.03 * reference);
    within5 += tsp.length_m <= 1.05 * reference;
    EXPECT_EQ(tsp.order.size(), rooms.nodes.size());
    EXPECT_EQ(greedy.order.size(), rooms.nodes.size());
  }
  EXPECT_EQ(within5, runs);
}

TEST(Route, BadOptionsAreAClearError) {
  RouteOptions bad;
  bad.tsp_restarts = 0;
  RandomStream rng(1);
  EXPECT_THROW(planRoute(randomProblem(3, 1), RouteStrategy::kTsp, bad, rng), InputError);
  EXPECT_THROW(parseRouteStrategy("qlearn"), InputError);
}

}  // namespace
}  // namespace marblebot
