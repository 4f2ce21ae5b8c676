#pragma once
// Small road maps for the learning tests, built in code.
#include <string>
#include <utility>
#include <vector>

#include "marblebot/core/random.h"
#include "marblebot/learning/road_map.h"

namespace marblebot::learning::testing {

/// A connected random graph of n nodes: a random spanning tree plus `extra` random edges.
inline RoadMap randomRoadMap(int n, int extra, std::uint64_t seed) {
  RandomStream random(seed);
  std::vector<RoadMapNode> nodes;
  const int worths[] = {5, 10, 15};
  for (int i = 0; i < n; ++i) {
    std::string id = "n";  // not "n" + to_string: GCC 12 warns falsely (-Wrestrict, PR 105329)
    id += std::to_string(i);
    nodes.push_back(
        {id, random.uniform(0, 20), random.uniform(0, 20), worths[random.uniformIndex(3)]});
  }
  std::vector<std::pair<int, int>> edges;
  for (int i = 1; i < n; ++i) edges.emplace_back(static_cast<int>(random.uniformIndex(i)), i);
  for (int k = 0; k < extra; ++k) {
    const int a = static_cast<int>(random.uniformIndex(n));
    const int b = static_cast<int>(random.uniformIndex(n));
    if (a != b) edges.emplace_back(a, b);
  }
  return makeRoadMap(nodes, edges, static_cast<int>(random.uniformIndex(n)), "random map");
}

}  // namespace marblebot::learning::testing
