#include "marblebot/control/open_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "marblebot/core/error.h"
#include "marblebot/motor/dc_motor.h"
#include "marblebot/sim/simulator.h"

namespace marblebot {
namespace {

namespace fs = std::filesystem;

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("marblebot_openloop_" + name);
  std::ofstream(p) << text;
  return p.string();
}

Config idealWheels() {
  Config c;
  c.odometry.wheel_radius_error_stddev = 0.0;
  c.odometry.track_width_error_stddev = 0.0;
  c.marbles.count = 0;
  c.lidar.rate_hz = 1.0;
  return c;
}

// Ground truth of one command run from rest in an empty 50 x 50 m world: the amount (deg or m)
// at the command's end and settle_s later.
std::pair<double, double> achieved(const Config& config, const CommandProfile& p) {
  OccupancyGrid world(500, 500, 0.1, {0, 0});
  for (int i = 0; i < 500; ++i)  // a closed border: walls for the world builder to find
    for (CellIndex c : {CellIndex{i, 0}, CellIndex{i, 499}, CellIndex{0, i}, CellIndex{499, i}})
      world.set(c, CellState::kOccupied);
  Simulator sim(world, config, {25, 25, 0});
  const OpenLoopController controller({p});
  const std::int64_t end = controller.endTick();
  const std::int64_t settle = std::llround(config.control.settle_s / config.sim.dt_s);
  const bool turn = p.command.kind == TimedCommandKind::kTurn;
  double sum = 0, at_end = 0;
  for (std::int64_t k = 0; k < end + settle; ++k) {
    sim.step(controller.command(k));
    const VelocityCommand v = sim.trueVelocity();
    if (k >= p.first_tick) sum += (turn ? v.turn_rate_rad_s : v.speed_m_s) * config.sim.dt_s;
    if (k == end - 1) at_end = sum;
  }
  return turn ? std::pair{radToDeg(at_end), radToDeg(sum)} : std::pair{at_end, sum};
}

TEST(OpenLoop, SeedCallsUseTheSeedSignConvention) {
  const TimedCommand turn = changeDirection(-80, 4, 5);  // the seed: 80 deg to the left
  EXPECT_EQ(turn.kind, TimedCommandKind::kTurn);
  EXPECT_DOUBLE_EQ(turn.amount, 80.0);
  EXPECT_DOUBLE_EQ(turn.duration_s, 4.0);
  EXPECT_DOUBLE_EQ(turn.start_s, 5.0);
  const TimedCommand move = changeSpeed(6, 5, 10);
  EXPECT_EQ(move.kind, TimedCommandKind::kMove);
  EXPECT_DOUBLE_EQ(move.amount, 6.0);
}

TEST(OpenLoop, ScriptReadsBothFormsAndDefaultsTheStart) {
  const std::string path = writeTemp("ok.yaml",
                                     "commands:\n"
                                     "  - {change_direction: [-80, 4, 5]}\n"
                                     "  - {move_m: 6, duration_s: 5}\n"
                                     "  - {turn_deg: -90, duration_s: 2, start_s: 20}\n");
  const auto c = loadOpenLoopScript(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].amount, 80.0);
  EXPECT_DOUBLE_EQ(c[1].start_s, 9.0);  // when the previous one ends: 5 + 4
  EXPECT_DOUBLE_EQ(c[2].amount, -90.0);
  EXPECT_DOUBLE_EQ(c[2].start_s, 20.0);
}

TEST(OpenLoop, BadScriptsNameFileEntryAndKey) {
  auto message = [](const std::string& text) {
    const std::string path = writeTemp("bad.yaml", text);
    try {
      loadOpenLoopScript(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("commands:\n  - {move_m: 1}\n"), testing::HasSubstr("duration_s"));
  EXPECT_THAT(message("commands:\n  - {move_m: x, duration_s: 1}\n"),
              testing::HasSubstr("commands[0].move_m"));
  EXPECT_THAT(message("commands:\n  - {spin: 1, duration_s: 1}\n"),
              testing::HasSubstr("unknown key 'spin'"));
  EXPECT_THAT(message("commands:\n  - {move_m: 1, duration_s: -1}\n"),
              testing::HasSubstr("duration_s -1: expected in (0, 3600] s"));
  EXPECT_THAT(message("commands: [\n"), testing::HasSubstr("bad.yaml"));
  // Found by tools/fuzz: a list as a key was a conversion error that escaped as an internal
  // error (tests/fuzz/open_loop/list-as-key-crash).
  EXPECT_THAT(message("commands:\n  - {change_speed:   32,[,18]}\n"),
              testing::HasSubstr("commands[0]: a key is a list"));
  EXPECT_THROW(loadOpenLoopScript("/nonexistent/script.yaml"), InputError);
}

TEST(OpenLoop, InfeasibleRequestsAreReported) {
  const Config c;
  const OpenLoopPlanner planner(c.robot, c.motor, c.sim.dt_s, c.control.settle_s);
  // 360 deg in 1 s needs at least 6.28 rad/s against a 2 rad/s limit; 20 m in 10 s 2 m/s.
  EXPECT_FALSE(planner.plan({TimedCommandKind::kTurn, 360, 1, 0}, ProfileShape::kShaped).feasible);
  const CommandProfile move =
      planner.plan({TimedCommandKind::kMove, 20, 10, 0}, ProfileShape::kShaped);
  EXPECT_FALSE(move.feasible);
  EXPECT_THAT(move.reason, testing::HasSubstr("limit 1.2"));
  EXPECT_TRUE(planner.plan({TimedCommandKind::kMove, 6, 10, 0}, ProfileShape::kShaped).feasible);
}

TEST(OpenLoop, ProfileIsHeldOverTheRequestedTicksAndWithinLimits) {
  const Config c;
  const OpenLoopPlanner planner(c.robot, c.motor, c.sim.dt_s, c.control.settle_s);
  const CommandProfile p =
      planner.plan({TimedCommandKind::kTurn, 90, 2, 1.5}, ProfileShape::kShaped);
  EXPECT_EQ(p.first_tick, 150);
  EXPECT_EQ(p.values.size(), 200u);
  for (double v : p.values) EXPECT_LE(std::abs(v), c.robot.max_turn_rate_rad_s);
}

TEST(OpenLoop, SameKindOverlapIsRejectedTurnAndMoveMayOverlap) {
  const Config c;
  const OpenLoopPlanner planner(c.robot, c.motor, c.sim.dt_s, c.control.settle_s);
  const auto a = planner.plan({TimedCommandKind::kMove, 1, 2, 0}, ProfileShape::kShaped);
  const auto b = planner.plan({TimedCommandKind::kMove, 1, 2, 1}, ProfileShape::kShaped);
  const auto t = planner.plan({TimedCommandKind::kTurn, 30, 2, 1}, ProfileShape::kShaped);
  EXPECT_THROW(OpenLoopController({a, b}), InputError);
  const OpenLoopController ok({a, t});
  EXPECT_GT(ok.command(150).speed_m_s, 0.0);
  EXPECT_GT(ok.command(150).turn_rate_rad_s, 0.0);
  EXPECT_EQ(ok.endTick(), 300);
}

// Acceptance 1 on ground truth, with ideal wheels (nothing the open loop cannot know): within
// 1% or 1 deg / 2 cm, at the command's end and settled.
TEST(OpenLoop, ShapedCommandsHitTheirTargetsOnGroundTruth) {
  const Config config = idealWheels();
  const OpenLoopPlanner planner(config.robot, config.motor, config.sim.dt_s,
                                config.control.settle_s);
  const TimedCommand requests[] = {
      {TimedCommandKind::kTurn, 10, 1, 0.2},   {TimedCommandKind::kTurn, 80, 4, 0.2},
      {TimedCommandKind::kTurn, -180, 2, 0.2}, {TimedCommandKind::kTurn, 360, 4, 0.2},
      {TimedCommandKind::kMove, 0.5, 1, 0.2},  {TimedCommandKind::kMove, 6, 5.5, 0.2},
      {TimedCommandKind::kMove, 20, 20, 0.2}};
  for (const TimedCommand& r : requests) {
    const CommandProfile p = planner.plan(r, ProfileShape::kShaped);
    ASSERT_TRUE(p.feasible) << r.amount << " in " << r.duration_s << ": " << p.reason;
    const auto [at_end, settled] = achieved(config, p);
    const double tol =
        std::max(0.01 * std::abs(r.amount), r.kind == TimedCommandKind::kTurn ? 1.0 : 0.02);
    EXPECT_NEAR(at_end, r.amount, tol) << r.amount << " in " << r.duration_s;
    EXPECT_NEAR(settled, r.amount, tol) << r.amount << " in " << r.duration_s;
  }
}

// Requests too tight for the smooth profile get hold-and-brake; the wheels must be at rest
// at the command's end, so the amount at the end equals the settled one (ground truth). With
// a brake a tick too long the robot turned ~1 deg back after the end.
TEST(OpenLoop, HoldAndBrakeStopsAtTheCommandsEnd) {
  const Config config = idealWheels();
  const OpenLoopPlanner planner(config.robot, config.motor, config.sim.dt_s,
                                config.control.settle_s);
  const TimedCommand requests[] = {{TimedCommandKind::kTurn, 80, 1, 0.2},
                                   {TimedCommandKind::kTurn, 180, 2, 0.2},
                                   {TimedCommandKind::kTurn, -360, 3.7, 0.2}};
  for (const TimedCommand& r : requests) {
    const CommandProfile p = planner.plan(r, ProfileShape::kShaped);
    ASSERT_TRUE(p.feasible) << r.amount << " in " << r.duration_s << ": " << p.reason;
    ASSERT_EQ(p.ramp_s, 0.0) << "expected the hold-and-brake profile for " << r.amount;
    const auto [at_end, settled] = achieved(config, p);
    EXPECT_NEAR(at_end, settled, 0.2) << r.amount << " in " << r.duration_s;
    EXPECT_NEAR(at_end, r.amount, 1.0) << r.amount << " in " << r.duration_s;
  }
}

// The naive command ends short by about v tau (1 - exp(-T / tau)) at the command's end (the
// wheel is a first-order lag with time constant tau, by hand), which the shaped one fixes.
TEST(OpenLoop, NaiveCommandLagsByTheMotorTimeConstant) {
  const Config config = idealWheels();
  const OpenLoopPlanner planner(config.robot, config.motor, config.sim.dt_s,
                                config.control.settle_s);
  const CommandProfile p = planner.plan({TimedCommandKind::kMove, 6, 6, 0.2}, ProfileShape::kNaive);
  const double tau = mechanicalTimeConstant(config.motor);
  const auto [at_end, settled] = achieved(config, p);
  EXPECT_NEAR(6.0 - at_end, 1.0 * tau * (1 - std::exp(-6 / tau)), 0.01);
  EXPECT_NEAR(settled, 6.0 - 1.0 * tau * std::exp(-config.control.settle_s / tau), 0.01);
}

// Issue #17: duration_s 1e7 ran out of memory (a profile value per tick), start_s 1e300
// reported completed and never ran. Durations, starts and amounts are bounded.
TEST(OpenLoop, ScriptTimesAndAmountsAreBounded) {
  const struct {
    const char* entry;
    const char* fragment;
  } cases[] = {{"{move_m: 1, duration_s: 1e7}", "duration_s 1e+07: expected in (0, 3600] s"},
               {"{move_m: 1, duration_s: 2, start_s: 1e300}", "start_s 1e+300"},
               {"{move_m: 1, duration_s: 2, start_s: 86399}", "within 86400 s"},
               {"{move_m: 1e300, duration_s: 2}", "|amount| <= 100000"},
               {"{turn_deg: .nan, duration_s: 2}", "turn_deg: expected a finite number"},
               {"{change_speed: [1, .inf, 0]}", "duration_s"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.entry);
    const std::string path = writeTemp("bounded.yaml", std::string("commands:\n  - ") + c.entry);
    try {
      loadOpenLoopScript(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace marblebot
