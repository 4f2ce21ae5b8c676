#pragma once
// Road map of the seed's marble game (seed section 6.2, figure 14): nodes standing for rooms,
// each with a worth of 5, 10 or 15 marbles (6.3), undirected edges for the paths between
// neighbouring rooms, and a start node. Loaded from YAML:
//   start: <node id>
//   nodes: [{id: <id>, x: <m>, y: <m>, worth: 5|10|15}, ...]
//   edges: [[id_a, id_b], ...]
// Ids are any YAML scalars (compared as text). Validation rejects unknown ids, duplicate ids,
// self loops, a disconnected graph and more nodes than the dense tabular state allows, with an
// InputError naming the file and the offending value (exit code 2 in the app).
#include <string>
#include <vector>

namespace marblebot::learning {

/// Most nodes a road map may have: the dense Q table holds 2^(n-1) visited sets per node
/// (20 nodes: 0.5 M sets per node, about 100-200 MB of float Q values for a sparse graph).
inline constexpr int kMaxRoadMapNodes = 20;

struct RoadMapNode {
  std::string id;
  double x_m = 0.0;  ///< world frame, for plots and optional move costs
  double y_m = 0.0;
  int worth = 10;  ///< marbles the room receives when drawn: 5 (low), 10 (normal), 15 (high)
};

struct RoadMap {
  std::vector<RoadMapNode> nodes;
  std::vector<std::vector<int>> neighbours;  ///< per node, adjacent node indices, sorted
  int start = 0;                             ///< index into nodes

  int size() const { return static_cast<int>(nodes.size()); }
  int degree(int node) const { return static_cast<int>(neighbours[node].size()); }
  /// Euclidean length of the edge between two nodes (m).
  double edgeLength(int a, int b) const;
  /// Index of the node with this id, or -1.
  int indexOf(const std::string& id) const;
};

/// Builds a road map from nodes and edges given by index; validates it (see validateRoadMap).
/// `source` names the input in error messages.
RoadMap makeRoadMap(std::vector<RoadMapNode> nodes, const std::vector<std::pair<int, int>>& edges,
                    int start, const std::string& source = "road map");

/// Throws InputError when the map is empty, too large (> kMaxRoadMapNodes), has a worth other
/// than 5/10/15, a self loop, or is not connected.
void validateRoadMap(const RoadMap& map, const std::string& source = "road map");

/// Loads and validates a road-map YAML file (format above).
RoadMap loadRoadMap(const std::string& path);

/// The road map as YAML in the format loadRoadMap reads.
std::string roadMapToYaml(const RoadMap& map);

}  // namespace marblebot::learning
