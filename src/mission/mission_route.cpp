#include "mission_route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/learning/road_map.h"
#include "marblebot/learning/route.h"
#include "marblebot/rooms/route.h"

namespace marblebot {

RouteMode parseRouteMode(const std::string& text, const std::string& flag) {
  if (text == "tsp") return RouteMode::kTsp;
  if (text == "greedy") return RouteMode::kGreedy;
  if (text == "qlearn") return RouteMode::kQLearn;
  throw InputError(flag + " '" + text + "': expected tsp, greedy or qlearn");
}

namespace mission_detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Geodesic length (m) from the start (problem index 0) through `order` (node ids, problem
// index id + 1).
double routeLengthM(const RouteProblem& p, const std::vector<int>& order) {
  double length = 0.0;
  int here = 0;
  for (int id : order) {
    const double leg = p.d(here, id + 1);
    if (std::isfinite(leg)) length += leg;
    here = id + 1;
  }
  return length;
}

std::vector<double> routeLegsM(const RouteProblem& p, const std::vector<int>& order) {
  std::vector<double> legs;
  int here = 0;
  for (int id : order) {
    legs.push_back(p.d(here, id + 1));
    here = id + 1;
  }
  return legs;
}

// Node i of the rooms is point i + 1 of the route problem (0 is the start).
double nodeDistance(const RouteProblem& p, int a, int b) {
  return p.d(a + 1, b + 1);
}

// k-medoids (Voronoi iteration) over geodesic distances, started from farthest-point seeds:
// the first medoid is the node nearest the start. Returns per node its group (0..k-1).
std::vector<int> groupNodes(const RouteProblem& p, const std::vector<int>& nodes, int k) {
  std::vector<int> medoids;
  int first = nodes.front();
  for (int n : nodes)
    if (p.d(0, n + 1) < p.d(0, first + 1)) first = n;
  medoids.push_back(first);
  while (static_cast<int>(medoids.size()) < k) {
    int farthest = -1;
    double best = -1.0;
    for (int n : nodes) {
      double nearest = kInf;
      for (int m : medoids) nearest = std::min(nearest, nodeDistance(p, n, m));
      if (nearest > best) best = nearest, farthest = n;
    }
    medoids.push_back(farthest);
  }
  std::vector<int> group(p.size() - 1, -1);
  for (int iteration = 0; iteration < 20; ++iteration) {
    for (int n : nodes) {
      int best = 0;
      for (int g = 1; g < k; ++g)
        if (nodeDistance(p, n, medoids[g]) < nodeDistance(p, n, medoids[best])) best = g;
      group[n] = best;
    }
    bool changed = false;
    for (int g = 0; g < k; ++g) {
      int best = medoids[g];
      double best_sum = kInf;
      for (int c : nodes) {
        if (group[c] != g) continue;
        double sum = 0.0;
        for (int n : nodes)
          if (group[n] == g) sum += nodeDistance(p, c, n);
        if (sum < best_sum) best_sum = sum, best = c;
      }
      changed |= best != medoids[g];
      medoids[g] = best;
    }
    if (!changed) break;
  }
  return group;
}

// Group edges from the room graph, then the shortest links joining what is still apart.
std::vector<std::pair<int, int>> groupEdges(const RouteProblem& p, const RoomDecomposition& rooms,
                                            const std::vector<int>& nodes,
                                            const std::vector<int>& group, int k) {
  std::vector<std::vector<bool>> linked(k, std::vector<bool>(k, false));
  for (const RoomEdge& e : rooms.edges) {
    const int a = group[e.a], b = group[e.b];
    if (a >= 0 && b >= 0 && a != b) linked[a][b] = linked[b][a] = true;
  }
  std::vector<int> component(k);
  auto relabel = [&] {
    std::iota(component.begin(), component.end(), 0);
    for (bool changed = true; changed;) {
      changed = false;
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b)
          if (linked[a][b] && component[b] > component[a])
            component[b] = component[a], changed = true;
    }
  };
  for (relabel(); std::count(component.begin(), component.end(), 0) < k; relabel()) {
    double best = kInf;
    int best_a = -1, best_b = -1;
    for (int a : nodes)
      for (int b : nodes)
        if (component[group[a]] == 0 && component[group[b]] != 0 && nodeDistance(p, a, b) < best)
          best = nodeDistance(p, a, b), best_a = group[a], best_b = group[b];
    if (best_a < 0) break;  // unreachable groups cannot be joined (they were filtered out)
    linked[best_a][best_b] = linked[best_b][best_a] = true;
  }
  std::vector<std::pair<int, int>> edges;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b)
      if (linked[a][b]) edges.emplace_back(a, b);
  return edges;
}

// Worth by area tertile: 5, 10, 15 marbles (seed section 6.3's low / normal / high rooms).
std::vector<int> groupWorths(const RoomDecomposition& rooms, const std::vector<int>& group, int k) {
  std::vector<double> area(k, 0.0);
  std::vector<bool> counted(rooms.cells.size(), false);
  for (const RoomNode& n : rooms.nodes) {
    if (group[n.id] < 0 || n.cell < 0 || counted[n.cell]) continue;
    counted[n.cell] = true;
    area[group[n.id]] += rooms.cells[n.cell].area_m2;
  }
  std::vector<int> by_area(k);
  std::iota(by_area.begin(), by_area.end(), 0);
  std::stable_sort(by_area.begin(), by_area.end(), [&](int a, int b) { return area[a] < area[b]; });
  std::vector<int> worth(k, 10);
  for (int rank = 0; rank < k; ++rank)
    worth[by_area[rank]] = rank * 3 < k ? 5 : rank * 3 < 2 * k ? 10 : 15;
  return worth;
}

// The groups of reachable nodes and, when there are two or more, their road map.
struct Grouping {
  std::vector<int> nodes;        // reachable node ids
  std::vector<int> unreachable;  // node ids
  std::vector<int> group;        // per node id, -1 when unreachable
  int groups = 0;
  std::optional<learning::RoadMap> map;
};

Grouping groupRooms(const RouteProblem& p, const RoomDecomposition& rooms, int max_groups) {
  Grouping g;
  for (int n = 0; n < p.size() - 1; ++n)
    (std::isfinite(p.d(0, n + 1)) ? g.nodes : g.unreachable).push_back(n);
  if (g.nodes.empty()) return g;
  const int k = std::min<int>(max_groups, static_cast<int>(g.nodes.size()));
  g.groups = k;
  g.group = groupNodes(p, g.nodes, k);
  std::vector<learning::RoadMapNode> road_nodes(k);
  const std::vector<int> worth = groupWorths(rooms, g.group, k);
  for (int i = 0; i < k; ++i) {
    Point2 sum{};
    int count = 0;
    for (int n : g.nodes)
      if (g.group[n] == i)
        sum.x += rooms.nodes[n].position.x, sum.y += rooms.nodes[n].position.y, ++count;
    road_nodes[i] = {"group" + std::to_string(i), sum.x / count, sum.y / count, worth[i]};
  }
  int start_node = g.nodes.front();
  for (int n : g.nodes)
    if (p.d(0, n + 1) < p.d(0, start_node + 1)) start_node = n;
  if (k >= 2)
    g.map = learning::makeRoadMap(road_nodes, groupEdges(p, rooms, g.nodes, g.group, k),
                                  g.group[start_node], "road map of the rooms");
  return g;
}

MissionRoute qlearnRoute(const RouteProblem& p, const RoomDecomposition& rooms,
                         const MissionSetup& setup) {
  MissionRoute route;
  const Grouping grouping = groupRooms(p, rooms, setup.mission.qlearn_clusters);
  const std::vector<int>& nodes = grouping.nodes;
  const std::vector<int>& group = grouping.group;
  const int k = grouping.groups;
  route.unreachable = grouping.unreachable;
  if (nodes.empty()) {
    route.description = "qlearn: no reachable node";
    return route;
  }
  std::vector<int> group_order;
  std::ostringstream text;
  if (!grouping.map) {
    group_order = {0};
    text << "qlearn: one group, nothing to learn";
  } else {
    const learning::RoadMap& map = *grouping.map;
    learning::QLearningOptions options;
    options.episodes = setup.mission.qlearn_episodes;
    RandomStream random(setup.seed, "qlearn");
    const learning::LearnedRoute learned = learning::learnVisitingOrder(map, options, random);
    group_order = learned.visiting_order;
    for (int g = 0; g < k; ++g)
      if (std::find(group_order.begin(), group_order.end(), g) == group_order.end())
        group_order.push_back(g);
    text.precision(4);
    text << "qlearn: " << k << " groups of rooms, learned return " << learned.learned_return
         << " (optimum " << learned.optimal_return << "), " << learned.updates << " updates"
         << (learned.visits_all ? "" : "; the greedy walk missed groups, appended");
  }
  // Within each group, nearest node first (geodesic), starting from where the robot is.
  int here = -1;  // -1: the start
  for (int g : group_order) {
    std::vector<int> left;
    for (int n : nodes)
      if (group[n] == g) left.push_back(n);
    while (!left.empty()) {
      auto nearest = std::min_element(left.begin(), left.end(), [&](int a, int b) {
        return p.d(here + 1, a + 1) < p.d(here + 1, b + 1);
      });
      here = *nearest;
      route.order.push_back(here);
      left.erase(nearest);
    }
  }
  route.description = text.str();
  route.length_m = routeLengthM(p, route.order);
  route.leg_m = routeLegsM(p, route.order);
  return route;
}

}  // namespace

MissionRoute planMissionRoute(const OccupancyGrid& grid, const DistanceField& field,
                              const RoomDecomposition& rooms, Point2 start, RouteMode mode,
                              const MissionSetup& setup) {
  const RouteOptions options = routeOptionsFromConfig(setup.robot, setup.rooms);
  const RouteProblem problem = makeRouteProblem(grid, field, rooms, start, options);
  if (mode == RouteMode::kQLearn) return qlearnRoute(problem, rooms, setup);
  RandomStream random(setup.seed, "route");
  const Route route =
      planRoute(problem, mode == RouteMode::kGreedy ? RouteStrategy::kGreedy : RouteStrategy::kTsp,
                options, random);
  MissionRoute result{route.order,
                      route.unreachable,
                      {},
                      routeLengthM(problem, route.order),
                      routeLegsM(problem, route.order)};
  std::ostringstream text;
  text.precision(4);
  text << routeStrategyName(route.strategy) << ": " << route.order.size() << " nodes, "
       << route.length_m << " m geodesic";
  if (!route.message.empty()) text << "; " << route.message;
  result.description = text.str();
  return result;
}

}  // namespace mission_detail

std::optional<learning::RoadMap> roomRoadMap(const OccupancyGrid& grid, const DistanceField& field,
                                             const RoomDecomposition& rooms, Point2 start,
                                             const Config& config) {
  const RouteProblem problem =
      makeRouteProblem(grid, field, rooms, start, routeOptionsFromConfig(config));
  return mission_detail::groupRooms(problem, rooms, config.mission.qlearn_clusters).map;
}

}  // namespace marblebot
