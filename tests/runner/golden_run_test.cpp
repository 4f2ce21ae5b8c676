// Golden run, in the manner of Box2D's determinism test (test/test_determinism.c): a fixed
// map, seed and duration give outputs whose hash is checked in. Any change of behaviour
// changes the hash; such a change must update kGoldenHash on purpose, and its commit must say
// why. Wall-clock fields of summary.json, the map path, the command (it holds paths) and the
// version are left out of the hash.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "marblebot/core/config.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/runner/run.h"

namespace marblebot {
namespace {

namespace fs = std::filesystem;

// smallworld, seed 7, 120 sim s, 5 marbles, every module on. Update on purpose only.
// Changed on purpose by #14: the exact distance field (to wall surfaces, not cell centres)
// moves nodes, start poses, marble spawns and the likelihood field; the grid planner replaces
// RRT-Connect with its wall-clock limit; the leg planner drops the detour point at a leg start;
// summary.world reports the lidar caster cost model (smallworld keeps the Box2D caster).
// Then summary.json gained time_limit_s (the limit in force); with that key left out of the
// hash, the run hashed to the previous value (0x1b10c997a593a60e): nothing else changed.
// Then the path follower measures turns over its look-ahead and holds the look-ahead point at a
// sharp turn (control.sharp_turn_deg): pure pursuit had cut corners into walls.
// Then summary.json gained "efficiency" (the oracle tour, evaluation only): nothing the run does
// changed (trajectory.csv and marbles.csv as before).
// Then issue #18's strategy changes came, switched off by default: the run hashes as before.
constexpr std::uint64_t kGoldenHash = 0x7e65b7c6062ed7a5ULL;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// FNV-1a, 64 bit.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t hash = 14695981039346656037ULL) {
  for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ULL;
  return hash;
}

std::string summaryWithoutWallClock(const fs::path& path) {
  nlohmann::json s = nlohmann::json::parse(readFile(path));
  // The map path depends on where the checkout is, the version on the release; the command
  // holds paths too.
  for (const char* key :
       {"wall_time_s", "real_time_factor", "profile", "map", "version", "command"})
    s.erase(key);
  return s.dump();
}

TEST(GoldenRun, SmallworldSeed7HashesToTheCheckedInValue) {
  const std::string source = MARBLEBOT_SOURCE_DIR;
  const fs::path out = fs::temp_directory_path() / ("marblebot-golden-" + std::to_string(getpid()));
  fs::remove_all(out);
  RunRequest request;
  request.config = loadConfig("", {"sim.seed=7", "sim.duration_s=120", "marbles.count=5"});
  request.config.avoidance.rules_file = source + "/" + request.config.avoidance.rules_file;
  const LoadedMap map = loadMap(source + "/maps/smallworld.yaml");
  const DistanceField field(map.grid);
  request.map = &map;
  request.start = chooseStartPose(std::nullopt, map, field, request.config.robot.radius_m);
  request.localization = LocalizationMode::kParticleFilter;
  request.out_dir = out.string();
  const RunOutcome outcome = runMission(request);
  ASSERT_TRUE(outcome.completed);
  ASSERT_GT(outcome.summary.distance_m, 10.0);  // the robot drove: the hash covers a real run
  std::uint64_t hash = fnv1a(readFile(out / "trajectory.csv"));
  hash = fnv1a(readFile(out / "marbles.csv"), hash);
  hash = fnv1a(readFile(out / "estimate.tum"), hash);
  hash = fnv1a(summaryWithoutWallClock(out / "summary.json"), hash);
  fs::remove_all(out);
  EXPECT_EQ(hash, kGoldenHash) << std::hex << "the golden run now hashes to 0x" << hash
                               << "ULL: if the behaviour changed on purpose, set kGoldenHash to "
                                  "it and say why in the commit";
}

}  // namespace
}  // namespace marblebot
