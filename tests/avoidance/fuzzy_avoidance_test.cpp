#include "marblebot/avoidance/fuzzy_avoidance.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

namespace fs = std::filesystem;
const std::string kDefaultRules = std::string(MARBLEBOT_SOURCE_DIR) + "/config/avoidance.fll";
const std::string kSeedRules = std::string(MARBLEBOT_SOURCE_DIR) + "/config/avoidance-seed.fll";

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("marblebot_fuzzy_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// A 200-beam, 270-degree scan whose beams read `left`, `centre`, `right` in the three sectors
// (centre |angle| <= 27 deg) and nothing beyond.
LaserScan sectorScan(double left, double centre, double right) {
  LaserScan s;
  s.angle_min_rad = degToRad(-135);
  s.angle_increment_rad = degToRad(270.0 / 199);
  s.range_max_m = 10;
  for (int i = 0; i < 200; ++i) {
    const double a = s.beamAngle(i);
    s.ranges.push_back(a > degToRad(27) ? left : (a < -degToRad(27) ? right : centre));
  }
  return s;
}

FuzzyAvoidance makeAvoidance(const std::string& rules = kDefaultRules) {
  AvoidanceConfig c;
  c.rules_file = rules;
  return FuzzyAvoidance(c, RobotConfig{});
}

TEST(FuzzyRuleBase, BothShippedRuleBasesLoad) {
  EXPECT_TRUE(FuzzyRuleBase(kDefaultRules).hasGoalInput());
  EXPECT_FALSE(FuzzyRuleBase(kSeedRules).hasGoalInput());
}

TEST(FuzzyRuleBase, MissingFileNamesTheFile) {
  try {
    FuzzyRuleBase("/nonexistent/rules.fll");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("/nonexistent/rules.fll"));
  }
}

TEST(FuzzyRuleBase, MalformedFileGivesFuzzyliteMessageAndFileName) {
  const std::string bad = writeTemp(
      "malformed.fll", replaced(readText(kDefaultRules), "term: veryClose Ramp 0.600 0.350",
                                "term: veryClose Bogus 1 2"));
  try {
    FuzzyRuleBase{bad};
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr(bad));
    EXPECT_THAT(e.what(), testing::HasSubstr("Bogus"));  // fuzzylite names the unknown term
  }
}

TEST(FuzzyRuleBase, MismatchedVariablesAreRejected) {
  const std::string renamed =
      writeTemp("renamed.fll", replaced(readText(kSeedRules), "obstacleLeft", "obstacleWest"));
  EXPECT_THROW(FuzzyRuleBase{renamed}, InputError);
  const std::string no_conjunction =
      writeTemp("noconj.fll", replaced(readText(kSeedRules), "  conjunction: Minimum\n", ""));
  try {
    FuzzyRuleBase{no_conjunction};
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("conjunction"));
  }
}

TEST(FuzzyAvoidance, TurnsAwayFromANearWall) {
  FuzzyAvoidance a = makeAvoidance();
  const VelocityCommand left_wall = a.decide(sectorScan(0.5, 10, 10));
  EXPECT_LT(left_wall.turn_rate_rad_s, -0.5);  // CCW positive: negative turns right, away
  const VelocityCommand right_wall = a.decide(sectorScan(10, 10, 0.5));
  EXPECT_GT(right_wall.turn_rate_rad_s, 0.5);
  const VelocityCommand close_left = a.decide(sectorScan(0.75, 10, 10));
  EXPECT_LT(close_left.turn_rate_rad_s, -0.3);
}

TEST(FuzzyAvoidance, GoesStraightAndFastBetweenTwoEqualWalls) {
  FuzzyAvoidance a = makeAvoidance();
  for (double side : {0.9, 1.25}) {  // a door, a corridor
    const VelocityCommand c = a.decide(sectorScan(side, 10, side));
    EXPECT_NEAR(c.turn_rate_rad_s, 0.0, 0.05) << side;
    EXPECT_GT(c.speed_m_s, 0.5 * RobotConfig{}.max_speed_m_s) << side;
  }
}

TEST(FuzzyAvoidance, ObstacleAheadTurnsTowardsTheOpenSideAndEscapesOnTheSpot) {
  FuzzyAvoidance a = makeAvoidance();
  const VelocityCommand ahead = a.decide(sectorScan(0.8, 1.2, 4.0));
  EXPECT_LT(ahead.turn_rate_rad_s, -0.5);  // right is open
  const VelocityCommand blocked = a.decide(sectorScan(1.5, 0.4, 0.7));
  EXPECT_TRUE(a.status().escaping);
  EXPECT_DOUBLE_EQ(blocked.speed_m_s, 0.0);
  EXPECT_GT(blocked.turn_rate_rad_s, 0.0);  // left is more open
  // Committed: while the centre stays blocked the side does not flip.
  const VelocityCommand still = a.decide(sectorScan(0.7, 0.6, 1.5));
  EXPECT_GT(still.turn_rate_rad_s, 0.0);
  const VelocityCommand clear = a.decide(sectorScan(1.5, 3.0, 1.5));
  EXPECT_FALSE(a.status().escaping);
  EXPECT_GT(clear.speed_m_s, 0.3);
}

TEST(FuzzyAvoidance, BlendsWithTheGoalWhenTheWayIsOpen) {
  FuzzyAvoidance a = makeAvoidance();
  EXPECT_GT(a.decide(sectorScan(10, 10, 10), 1.2).turn_rate_rad_s, 0.3);
  EXPECT_LT(a.decide(sectorScan(10, 10, 10), -1.2).turn_rate_rad_s, -0.3);
  // Goal on the left behind a near left wall: the wall wins.
  EXPECT_LT(a.decide(sectorScan(0.45, 10, 10), 1.2).turn_rate_rad_s, 0.0);
}

TEST(FuzzyAvoidance, NoNanReachesTheCommand) {
  FuzzyAvoidance a = makeAvoidance(kSeedRules);
  LaserScan s = sectorScan(std::nan(""), INFINITY, -3);
  const VelocityCommand c = a.decide(s);
  EXPECT_TRUE(std::isfinite(c.speed_m_s));
  EXPECT_TRUE(std::isfinite(c.turn_rate_rad_s));
}

// Closed loop in the simulator (ground truth judges): the default rule base drives through the
// corridor fixture and out of the dead-end fixture without touching a wall or getting stuck.
struct ClosedLoopResult {
  int collisions = 0;
  double min_clearance = INFINITY;
  double mean_speed = 0.0;
  double stuck_share = 0.0;
};

ClosedLoopResult driveFor(const std::string& map_name, Pose2 start, double seconds) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/fixtures/" + map_name);
  const DistanceField field(map.grid);
  Config config;
  config.marbles.count = 0;
  Simulator sim(map.grid, config, start);
  config.avoidance.rules_file = kDefaultRules;
  FuzzyAvoidance a(config.avoidance, config.robot);
  VelocityCommand cmd;
  ClosedLoopResult r;
  std::deque<Point2> recent;  // every 0.1 s, the last 10 s
  int judged = 0, stuck = 0;
  double distance_m = 0;
  const int ticks = static_cast<int>(seconds / config.sim.dt_s);
  for (int k = 0; k < ticks; ++k) {
    const StepResult step = sim.step(cmd);
    if (step.scan) cmd = a.decide(*step.scan);
    const Pose2 p = sim.truePose();
    distance_m += std::abs(sim.trueVelocity().speed_m_s) * config.sim.dt_s;
    r.min_clearance = std::min(r.min_clearance, field.atWorld({p.x, p.y}) - config.robot.radius_m);
    if (k % 10 == 9) {
      recent.push_back({p.x, p.y});
      if (recent.size() > 101) recent.pop_front();
      if (recent.size() == 101) ++judged, stuck += distance(recent.front(), recent.back()) < 0.2;
    }
  }
  r.collisions = sim.collisionCount();
  r.mean_speed = distance_m / sim.time();
  r.stuck_share = judged ? double(stuck) / judged : 0.0;
  return r;
}

TEST(FuzzyAvoidanceClosedLoop, CorridorWithoutCollisionOrStall) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/fixtures/corridor.yaml");
  const ClosedLoopResult r = driveFor("corridor.yaml", *map.start_pose, 120.0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.min_clearance, 0.0);
  EXPECT_GT(r.mean_speed, 0.5);
  EXPECT_LT(r.stuck_share, 0.02);
}

TEST(FuzzyAvoidanceClosedLoop, EscapesTheDeadEnd) {
  const LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/fixtures/dead_end.yaml");
  const ClosedLoopResult r = driveFor("dead_end.yaml", *map.start_pose, 120.0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.stuck_share, 0.02);
}

}  // namespace
}  // namespace marblebot
