// Road-map loading and validation: the shipped bigworld road map, and every kind of bad map.
#include "marblebot/learning/road_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "marblebot/core/error.h"

namespace marblebot::learning {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("marblebot_learning_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string loadError(const std::string& name, const std::string& text) {
  try {
    loadRoadMap(writeTemp(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RoadMap, BigworldHasSeventeenConnectedNodesLikeTheSeed) {
  const RoadMap map = loadRoadMap(MARBLEBOT_SOURCE_DIR "/maps/bigworld.roadmap.yaml");
  EXPECT_EQ(map.size(), 17);
  EXPECT_EQ(map.nodes[map.start].id, "entrance_hall");
  int edges = 0, max_degree = 0, min_degree = 99;
  for (int i = 0; i < map.size(); ++i) {
    edges += map.degree(i);
    max_degree = std::max(max_degree, map.degree(i));
    min_degree = std::min(min_degree, map.degree(i));
  }
  EXPECT_EQ(edges / 2, 24);  // counted by hand in the YAML
  EXPECT_EQ(min_degree, 1);  // seed 6.2: from one to at most five actions
  EXPECT_EQ(max_degree, 5);
  // Nodes lie inside the map (84 x 56 m).
  for (const auto& n : map.nodes) {
    EXPECT_GT(n.x_m, 0.0);
    EXPECT_LT(n.x_m, 84.0);
    EXPECT_GT(n.y_m, 0.0);
    EXPECT_LT(n.y_m, 56.0);
  }
}

TEST(RoadMap, RoundTripsThroughYaml) {
  const RoadMap map = loadRoadMap(MARBLEBOT_SOURCE_DIR "/maps/bigworld.roadmap.yaml");
  const RoadMap again = loadRoadMap(writeTemp("roundtrip.yaml", roadMapToYaml(map)));
  ASSERT_EQ(again.size(), map.size());
  EXPECT_EQ(again.neighbours, map.neighbours);
  EXPECT_EQ(again.start, map.start);
}

TEST(RoadMap, UnknownNodeIdInAnEdgeIsNamed) {
  const std::string error = loadError("unknown.yaml",
                                      "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
                                      "  - {id: b, x: 1, y: 0, worth: 10}\nedges:\n  - [a, c]\n");
  EXPECT_THAT(error, ::testing::HasSubstr("edges[0]: unknown node id 'c'"));
}

TEST(RoadMap, UnknownStartIsNamed) {
  const std::string error = loadError("start.yaml",
                                      "start: z\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
                                      "  - {id: b, x: 1, y: 0, worth: 10}\nedges:\n  - [a, b]\n");
  EXPECT_THAT(error, ::testing::HasSubstr("start: unknown node id 'z'"));
}

TEST(RoadMap, DisconnectedMapIsRejected) {
  const std::string error =
      loadError("disconnected.yaml",
                "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
                "  - {id: b, x: 1, y: 0, worth: 10}\n  - {id: c, x: 2, y: 0, worth: 15}\n"
                "edges:\n  - [a, b]\n");
  EXPECT_THAT(error, ::testing::HasSubstr("disconnected: node 'c'"));
}

TEST(RoadMap, TooLargeMapIsRejected) {
  std::string text = "start: n0\nnodes:\n";
  for (int i = 0; i <= kMaxRoadMapNodes; ++i)
    text += "  - {id: n" + std::to_string(i) + ", x: 0, y: 0, worth: 10}\n";
  text += "edges:\n";
  for (int i = 0; i < kMaxRoadMapNodes; ++i)
    text += "  - [n" + std::to_string(i) + ", n" + std::to_string(i + 1) + "]\n";
  EXPECT_THAT(loadError("large.yaml", text), ::testing::HasSubstr("too large: 21 nodes"));
}

TEST(RoadMap, BadWorthDuplicateIdAndSelfLoopAreRejected) {
  EXPECT_THAT(
      loadError("worth.yaml", "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 7}\nedges: []\n"),
      ::testing::HasSubstr("worth 7: expected 5, 10 or 15"));
  EXPECT_THAT(loadError("dup.yaml",
                        "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
                        "  - {id: a, x: 1, y: 0, worth: 5}\nedges:\n  - [a, a]\n"),
              ::testing::HasSubstr("duplicate node id 'a'"));
  EXPECT_THAT(loadError("loop.yaml",
                        "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
                        "  - {id: b, x: 1, y: 0, worth: 5}\nedges:\n  - [a, b]\n  - [b, b]\n"),
              ::testing::HasSubstr("own neighbour"));
  EXPECT_THAT(loadError("missing.yaml", "start: a\nnodes: []\nedges: []\n"),
              ::testing::HasSubstr("start: unknown node id 'a'"));
  EXPECT_THAT(loadError("garbage.yaml", "nodes: [1, 2\n"), ::testing::HasSubstr("not valid YAML"));
  EXPECT_THAT(loadError("key.yaml", "start: a\nnodez: []\n"),
              ::testing::HasSubstr("unknown key 'nodez'"));
}

// Issue #17: a folder given as the road map, or coordinates of 1e308 (distances overflow to
// infinity), were internal errors.
TEST(RoadMap, AFolderOrHugeCoordinatesAreInputErrors) {
  const auto folder = std::filesystem::temp_directory_path() / "marblebot_learning_a_folder";
  std::filesystem::create_directories(folder);
  try {
    loadRoadMap(folder.string());
    ADD_FAILURE() << "a folder loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  const std::string far = loadError("far.yaml",
                                    "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
                                    "  - {id: b, x: 1e308, y: 0, worth: 10}\nedges:\n  - [a, b]\n");
  EXPECT_NE(far.find("nodes[1].x 1e+308: expected |value| <= 1e+06 m"), std::string::npos) << far;
}

}  // namespace
}  // namespace marblebot::learning
