// Road-map loading and validation (seed section 6.2; format in road_map.h).
#include "marblebot/learning/road_map.h"

#include <yaml-cpp/yaml.h>
#include <filesystem>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot::learning {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

std::string scalarText(const YAML::Node& node, const std::string& source,
                       const std::string& where) {
  if (!node || !node.IsScalar()) fail(source, where + ": expected a node id (a scalar)");
  return node.Scalar();
}

double readNumber(const YAML::Node& node, const std::string& source, const std::string& where) {
  if (!node || !node.IsScalar()) fail(source, where + ": expected a number");
  try {
    const double value = node.as<double>();
    if (!std::isfinite(value)) fail(source, where + ": expected a finite number");
    return value;
  } catch (const YAML::Exception&) {
    fail(source, where + " '" + node.Scalar() + "': expected a number");
  }
}

// Node positions (m): as wide as a city, so that distances and rewards stay finite.
constexpr double kMaxCoordinateM = 1e6;

double readCoordinate(const YAML::Node& node, const std::string& source, const std::string& where) {
  const double value = readNumber(node, source, where);
  if (std::abs(value) > kMaxCoordinateM) {
    std::ostringstream text;
    text << where << " " << value << ": expected |value| <= " << kMaxCoordinateM << " m";
    fail(source, text.str());
  }
  return value;
}

// Breadth-first search from node 0: the indices of the nodes it reaches.
std::vector<bool> reachableFromFirst(const RoadMap& map) {
  std::vector<bool> seen(map.nodes.size(), false);
  std::vector<int> queue{0};
  seen[0] = true;
  for (std::size_t head = 0; head < queue.size(); ++head)
    for (int next : map.neighbours[queue[head]])
      if (!seen[next]) {
        seen[next] = true;
        queue.push_back(next);
      }
  return seen;
}

}  // namespace

double RoadMap::edgeLength(int a, int b) const {
  return std::hypot(nodes[a].x_m - nodes[b].x_m, nodes[a].y_m - nodes[b].y_m);
}

int RoadMap::indexOf(const std::string& id) const {
  for (int i = 0; i < size(); ++i)
    if (nodes[i].id == id) return i;
  return -1;
}

void validateRoadMap(const RoadMap& map, const std::string& source) {
  if (map.nodes.empty())
    fail(source, "no nodes: expected 1 to " + std::to_string(kMaxRoadMapNodes) + " nodes");
  if (map.size() > kMaxRoadMapNodes)
    fail(source, "too large: " + std::to_string(map.size()) +
                     " nodes, the tabular state (node + "
                     "visited flags of the others) allows at most " +
                     std::to_string(kMaxRoadMapNodes));
  if (map.neighbours.size() != map.nodes.size()) fail(source, "neighbour lists do not match nodes");
  std::set<std::string> ids;
  for (const RoadMapNode& node : map.nodes) {
    if (!ids.insert(node.id).second) fail(source, "duplicate node id '" + node.id + "'");
    if (node.worth != 5 && node.worth != 10 && node.worth != 15)
      fail(source,
           "node '" + node.id + "' worth " + std::to_string(node.worth) + ": expected 5, 10 or 15");
  }
  if (map.start < 0 || map.start >= map.size()) fail(source, "start node out of range");
  for (int i = 0; i < map.size(); ++i)
    for (int j : map.neighbours[i]) {
      if (j < 0 || j >= map.size()) fail(source, "edge to a node index out of range");
      if (j == i)
        fail(source, "edge [" + map.nodes[i].id + ", " + map.nodes[i].id +
                         "]: a node cannot be its own neighbour");
    }
  const std::vector<bool> seen = reachableFromFirst(map);
  for (int i = 0; i < map.size(); ++i)
    if (!seen[i])
      fail(source, "disconnected: node '" + map.nodes[i].id + "' cannot be reached from node '" +
                       map.nodes[0].id + "'; every node must be reachable");
}

RoadMap makeRoadMap(std::vector<RoadMapNode> nodes, const std::vector<std::pair<int, int>>& edges,
                    int start, const std::string& source) {
  RoadMap map;
  map.nodes = std::move(nodes);
  map.start = start;
  map.neighbours.assign(map.nodes.size(), {});
  for (const auto& [a, b] : edges) {
    if (a < 0 || b < 0 || a >= map.size() || b >= map.size())
      fail(source,
           "edge [" + std::to_string(a) + ", " + std::to_string(b) + "]: node index out of range");
    if (a == b) {
      map.neighbours[a].push_back(b);  // reported by validateRoadMap with the node's id
      continue;
    }
    map.neighbours[a].push_back(b);
    map.neighbours[b].push_back(a);
  }
  for (auto& list : map.neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());  // repeated edges: one action
  }
  validateRoadMap(map, source);
  return map;
}

RoadMap loadRoadMap(const std::string& path) {
  std::error_code ignored;
  if (!std::filesystem::is_regular_file(path, ignored))
    fail(path, std::filesystem::exists(path, ignored)
                   ? "is not a regular file (a folder?); expected a road-map YAML file"
                   : "does not exist; expected a road-map YAML file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot read the road-map file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) fail(path, "expected a mapping with start, nodes and edges");
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (key != "start" && key != "nodes" && key != "edges")
      fail(path, "unknown key '" + key + "': expected start, nodes, edges");
  }
  const YAML::Node yaml_nodes = root["nodes"];
  if (!yaml_nodes || !yaml_nodes.IsSequence())
    fail(path, "nodes: expected a list of {id, x, y, worth}");
  if (static_cast<int>(yaml_nodes.size()) > kMaxRoadMapNodes)
    fail(path, "too large: " + std::to_string(yaml_nodes.size()) +
                   " nodes, the tabular state (node + visited flags of the others) allows at "
                   "most " +
                   std::to_string(kMaxRoadMapNodes));
  std::vector<RoadMapNode> nodes;
  for (std::size_t i = 0; i < yaml_nodes.size(); ++i) {
    const YAML::Node n = yaml_nodes[i];
    const std::string where = "nodes[" + std::to_string(i) + "]";
    if (!n.IsMap()) fail(path, where + ": expected {id, x, y, worth}");
    for (const auto& entry : n) {
      const std::string key = entry.first.Scalar();
      if (key != "id" && key != "x" && key != "y" && key != "worth")
        fail(path, where + ": unknown key '" + key + "': expected id, x, y, worth");
    }
    RoadMapNode node;
    node.id = scalarText(n["id"], path, where + ".id");
    node.x_m = readCoordinate(n["x"], path, where + ".x");
    node.y_m = readCoordinate(n["y"], path, where + ".y");
    const double worth = readNumber(n["worth"], path, where + ".worth");
    if (worth != 5 && worth != 10 && worth != 15) {
      std::ostringstream text;
      text << where << ".worth " << worth << ": expected 5, 10 or 15";
      fail(path, text.str());
    }
    node.worth = static_cast<int>(worth);
    nodes.push_back(node);
  }
  auto index = [&](const std::string& id, const std::string& where) {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].id == id) return static_cast<int>(i);
    fail(path, where + ": unknown node id '" + id + "'");
  };
  const YAML::Node yaml_edges = root["edges"];
  if (!yaml_edges || !yaml_edges.IsSequence()) fail(path, "edges: expected a list of [id_a, id_b]");
  std::vector<std::pair<int, int>> edges;
  for (std::size_t i = 0; i < yaml_edges.size(); ++i) {
    const YAML::Node e = yaml_edges[i];
    const std::string where = "edges[" + std::to_string(i) + "]";
    if (!e.IsSequence() || e.size() != 2) fail(path, where + ": expected [id_a, id_b]");
    edges.emplace_back(index(scalarText(e[0], path, where), where),
                       index(scalarText(e[1], path, where), where));
  }
  const int start = index(scalarText(root["start"], path, "start"), "start");
  return makeRoadMap(std::move(nodes), edges, start, path);
}

std::string roadMapToYaml(const RoadMap& map) {
  std::ostringstream out;
  out << "start: " << map.nodes[map.start].id << "\nnodes:\n";
  for (const RoadMapNode& n : map.nodes)
    out << "  - {id: " << n.id << ", x: " << n.x_m << ", y: " << n.y_m << ", worth: " << n.worth
        << "}\n";
  out << "edges:\n";
  for (int i = 0; i < map.size(); ++i)
    for (int j : map.neighbours[i])
      if (j > i) out << "  - [" << map.nodes[i].id << ", " << map.nodes[j].id << "]\n";
  return out.str();
}

}  // namespace marblebot::learning
