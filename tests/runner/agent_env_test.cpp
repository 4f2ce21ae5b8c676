// The agent env (runner/agent_env.h): the same actions give the same observations as a plain
// Episode playing them (agent_env_reference.h), reruns are identical, the episode ends as
// documented, and bad input is an exception, never a crash.
#include "marblebot/runner/agent_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "marblebot/core/error.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/runner/agent_env_reference.h"
#include "marblebot/runner/run.h"
#include "marblebot/sim/camera.h"

namespace marblebot {
namespace {

struct Fixture {
  LoadedMap map = loadMap(std::string(MARBLEBOT_SOURCE_DIR) + "/maps/smallworld.yaml");
  Config config = loadConfig("", {"marbles.count=5"});
  Pose2 start() const {
    const DistanceField field(map.grid);
    return chooseStartPose(std::nullopt, map, field, config.robot.radius_m);
  }
  AgentEnvSpec spec() const {
    AgentEnvSpec s;
    s.grid = &map.grid;
    s.config = config;
    s.start = start();
    return s;
  }
};

// A varied action sequence: forward, turns both ways, reverse, a stop.
std::vector<VelocityCommand> actions(int steps) {
  std::vector<VelocityCommand> out;
  for (int k = 0; k < steps; ++k)
    out.push_back({0.9 * std::sin(0.13 * k) + 0.2, 1.5 * std::cos(0.29 * k)});
  return out;
}

struct Trace {
  std::vector<float> lidar;
  std::vector<double> odometry;
};

Trace rollout(AgentEnv& env, std::uint64_t seed, const std::vector<VelocityCommand>& commands) {
  Trace trace;
  std::vector<float> lidar(env.beams());
  double odometry[3];
  auto record = [&] {
    env.observe({lidar.data(), odometry});
    trace.lidar.insert(trace.lidar.end(), lidar.begin(), lidar.end());
    trace.odometry.insert(trace.odometry.end(), odometry, odometry + 3);
  };
  env.reset(seed);
  record();
  for (const VelocityCommand& c : commands) {
    env.step({c.speed_m_s, c.turn_rate_rad_s});
    record();
  }
  return trace;
}

TEST(AgentEnv, GivesThePlainEpisodesObservationsForTheSameActions) {
  Fixture f;
  AgentEnv env(f.spec());
  const std::vector<VelocityCommand> commands = actions(60);
  const Trace trace = rollout(env, 11, commands);
  const ReferenceRollout reference =
      referenceRollout(f.map.grid, f.config, f.start(), 11, commands);
  ASSERT_EQ(reference.lidar.size(), commands.size() + 1);
  const std::size_t beams = static_cast<std::size_t>(env.beams());
  double travelled = 0.0;
  for (std::size_t k = 0; k < reference.lidar.size(); ++k) {
    for (std::size_t i = 0; i < beams; ++i)
      ASSERT_EQ(trace.lidar[k * beams + i], reference.lidar[k][i]) << "step " << k << " beam " << i;
    ASSERT_EQ(trace.odometry[3 * k], reference.odometry[k].x) << "step " << k;
    ASSERT_EQ(trace.odometry[3 * k + 1], reference.odometry[k].y) << "step " << k;
    ASSERT_EQ(trace.odometry[3 * k + 2], reference.odometry[k].theta) << "step " << k;
    if (k > 0)
      travelled += std::hypot(reference.odometry[k].x - reference.odometry[k - 1].x,
                              reference.odometry[k].y - reference.odometry[k - 1].y);
  }
  EXPECT_GT(travelled, 1.0);  // the robot moved: the comparison covers a real drive
}

TEST(AgentEnv, SameSeedSameTraceOtherSeedOtherTrace) {
  Fixture f;
  AgentEnv env(f.spec());
  const std::vector<VelocityCommand> commands = actions(20);
  const Trace a = rollout(env, 3, commands);
  const Trace b = rollout(env, 3, commands);
  const Trace c = rollout(env, 4, commands);
  EXPECT_EQ(a.lidar, b.lidar);
  EXPECT_EQ(a.odometry, b.odometry);
  EXPECT_NE(a.lidar, c.lidar);
}

TEST(AgentEnv, TruncatesAtTheTimeLimitWithTheTimePenalty) {
  Fixture f;
  f.config.env.time_limit_s = 0.35;  // 35 ticks: the standing tick, 3 full steps, 4 ticks
  AgentEnv env(f.spec());
  env.reset(1);
  for (int k = 0; k < 3; ++k) {
    const AgentStepResult r = env.step({0.0, 0.0});
    EXPECT_FALSE(r.truncated);
    EXPECT_EQ(r.ticks, 10);
    EXPECT_NEAR(r.reward, -0.1 * f.config.env.time_penalty_per_s, 1e-12);
  }
  const AgentStepResult last = env.step({0.0, 0.0});
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_EQ(last.ticks, 4);
  EXPECT_TRUE(env.done());
  EXPECT_THROW(env.step({0.0, 0.0}), RunError);
  env.reset(2);
  EXPECT_NO_THROW(env.step({0.0, 0.0}));
}

TEST(AgentEnv, ACollisionIsPenalisedAndCanTerminate) {
  Fixture f;
  f.config.env.terminate_on_collision = true;
  f.config.marbles.count = 0;
  AgentEnv env(f.spec());
  env.reset(1);
  AgentStepResult r;
  int steps = 0;
  while (!env.done() && steps++ < 600) r = env.step({1.2, 0.0});  // straight into a wall
  ASSERT_TRUE(r.terminated);
  EXPECT_EQ(r.collisions, 1);
  EXPECT_LT(r.reward, -0.9 * f.config.env.collision_penalty);
}

TEST(AgentEnv, BadInputIsAnExceptionNamingIt) {
  Fixture f;
  AgentEnv env(f.spec());
  EXPECT_THROW(env.step({0.0, 0.0}), RunError);  // before reset
  env.reset(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(env.step({nan, 0.0}), InputError);
  EXPECT_THROW(env.step({0.0, std::numeric_limits<double>::infinity()}), InputError);
  AgentEnvSpec truth = f.spec();
  truth.localization = LocalizationMode::kTruth;
  EXPECT_THROW(AgentEnv{truth}, InputError);
  AgentEnvSpec short_period = f.spec();
  short_period.config.env.decision_period_s = 0.001;
  EXPECT_THROW(AgentEnv{short_period}, InputError);
}

TEST(AgentEnv, CameraFrameIsRgbOfTheConfiguredSize) {
  Fixture f;
  AgentEnvSpec spec = f.spec();
  spec.camera = true;
  spec.config.marbles.count = 20;
  AgentEnv env(spec);
  env.reset(5);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(env.cameraWidth()) * env.cameraHeight() *
                                3);
  env.observe({.camera = rgb.data()});
  long sum = 0;
  for (std::uint8_t v : rgb) sum += v;
  EXPECT_GT(sum, 0);
  const auto* frame = env.episode()->lastFrame();
  ASSERT_NE(frame, nullptr);
  EXPECT_EQ(rgb[0], frame->bgr[2]);  // RGB from BGR
  EXPECT_EQ(rgb[2], frame->bgr[0]);
}

TEST(AgentEnv, WheelSpeedsDriveLikeTheVelocityTheyMake) {
  Fixture f;
  AgentEnvSpec wheels = f.spec();
  wheels.action = ActionKind::kWheelSpeeds;
  AgentEnv a(wheels), b(f.spec());
  const double track = f.config.robot.track_width_m;
  const Trace ta = rollout(a, 2, {{0.3, 0.5}}), tb = rollout(b, 2, {{0.4, 0.2 / track}});
  EXPECT_EQ(ta.odometry, tb.odometry);  // wheels (0.3, 0.5) = 0.4 m/s, 0.2 / track rad/s
}

}  // namespace
}  // namespace marblebot
