// ReactiveWander (src/mission/wander.cpp, issue #4's wander coverage): seeded tie-breaks and
// turning into side openings, on hand-built scans whose geometry is computed here.
#include "marblebot/mission/wander.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The default lidar: 200 beams over 270 deg, mounted at the robot centre here so that beam
// angles are robot-frame bearings.
LaserScan scanOf(double (*range_at)(double bearing_rad), double stamp_s) {
  LaserScan s;
  s.stamp_s = stamp_s;
  s.angle_min_rad = degToRad(-135.0);
  s.angle_increment_rad = degToRad(270.0) / 199.0;
  s.range_min_m = 0.08;
  s.range_max_m = 10.0;
  for (int i = 0; i < 200; ++i) s.ranges.push_back(range_at(s.beamAngle(i)));
  return s;
}

// A corridor along x, walls at y = +-1 m, open ahead; on the left a doorway 1.7 m wide
// (bearings 50-130 deg) into a room 6 m deep.
double corridorWithLeftDoor(double a) {
  if (a > degToRad(50) && a < degToRad(130)) return 6.0 / std::sin(a);
  const double s = std::abs(std::sin(a));
  const double r = s > 1e-9 ? 1.0 / s : kInf;
  return r <= 10.0 ? r : kInf;
}

// A dead end, symmetric: wall 0.5 m ahead, side walls at +-1 m.
double symmetricDeadEnd(double a) {
  const double ahead = std::cos(a) > 1e-9 ? 0.5 / std::cos(a) : kInf;
  const double side = std::abs(std::sin(a)) > 1e-9 ? 1.0 / std::abs(std::sin(a)) : kInf;
  return std::min(ahead, side);
}

TEST(ReactiveWander, SameSeedSameCommandsAndTiesBreakBothWays) {
  int left = 0, right = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    ReactiveWander a(WanderConfig{}, RobotConfig{}, RandomStream(seed, "behaviour"));
    ReactiveWander b(WanderConfig{}, RobotConfig{}, RandomStream(seed, "behaviour"));
    const VelocityCommand ca = a.decide(scanOf(symmetricDeadEnd, 0.0));
    const VelocityCommand cb = b.decide(scanOf(symmetricDeadEnd, 0.0));
    EXPECT_EQ(ca.turn_rate_rad_s, cb.turn_rate_rad_s);
    EXPECT_EQ(ca.speed_m_s, 0.0);  // blocked: turn on the spot
    (ca.turn_rate_rad_s > 0 ? left : right) += 1;
  }
  // Both sides are equally open: the direction is the seed's, not always left.
  EXPECT_GT(left, 0);
  EXPECT_GT(right, 0);
}

// Driving down the corridor: the seeds whose wander turns on the spot while the way ahead is
// clear; every such turn must go left, by about the doorway's usable bearing (no opening on the
// right).
int seedsTurningIntoTheDoor(const WanderConfig& config, double within_s) {
  int turned = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    ReactiveWander w(config, RobotConfig{}, RandomStream(seed, "behaviour"));
    double turn_rad = 0.0;
    bool turning = false, done = false;
    for (int k = 0; k < std::lround(within_s * 10) + 40 && !done; ++k) {  // scans at 10 Hz
      const VelocityCommand c = w.decide(scanOf(corridorWithLeftDoor, 0.1 * k));
      const bool in_place = c.speed_m_s == 0.0 && c.turn_rate_rad_s != 0.0;
      if (in_place) {
        EXPECT_GT(c.turn_rate_rad_s, 0.0) << "seed " << seed << " turned right at " << 0.1 * k;
        if (!turning && 0.1 * k > within_s) break;
        turn_rad += c.turn_rate_rad_s * 0.1;
        turning = true;
      } else if (turning) {
        done = true;
      }
    }
    if (!done) continue;
    ++turned;
    // Usable part of the doorway: 50..130 deg less the robot's half width (0.4 m) at the door
    // jambs' range 1/sin(50 deg), asin(0.4 sin 50deg) = 17.8 deg; one scan of quantisation.
    EXPECT_GE(radToDeg(turn_rad), 50 + 17.8 - 7.0) << "seed " << seed;
    EXPECT_LE(radToDeg(turn_rad), 130 - 17.8 + 7.0) << "seed " << seed;
  }
  return turned;
}

TEST(ReactiveWander, RandomLooksTakeTheOnlySideOpening) {
  WanderConfig config;
  config.explore_random_share = 1.0;  // every scheduled look picks a random opening
  // The first look comes within explore_max_s; the door is the only usable opening.
  EXPECT_EQ(seedsTurningIntoTheDoor(config, config.explore_max_s + 0.1), 20);
}

TEST(ReactiveWander, GuidedLooksTakeTheDoorForSomeSeeds) {
  // Guided by the novelty memory and a random preferred direction: some seeds prefer the left.
  EXPECT_GE(seedsTurningIntoTheDoor(WanderConfig{}, 60.0), 1);
}

TEST(ReactiveWander, ExploreTimesOutOfOrderAreAnInputError) {
  WanderConfig config;
  config.explore_min_s = 5.0;
  config.explore_max_s = 2.0;
  EXPECT_THROW(ReactiveWander(config, RobotConfig{}, RandomStream(1, "behaviour")), InputError);
}

// A marble (disc of radius 0.1 m) 0.6 m straight ahead in open space; the robot only turns
// here (the test integrates the commanded turn rate). The wander must turn one way only, then
// drive, with the disc out of the corridor its body sweeps. An earlier version turned to and
// fro in front of a marble for minutes (issue #5 soak, seed 5).
TEST(ReactiveWander, TurnsAwayFromAMarbleAheadThenDrives) {
  constexpr double kDiscX = 0.6, kDiscR = 0.1;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    ReactiveWander w(WanderConfig{}, RobotConfig{}, RandomStream(seed, "behaviour"));
    double heading = 0.0;
    int turn_sign = 0;
    bool drove = false;
    for (int k = 0; k < 50 && !drove; ++k) {  // 5 s of scans at 10 Hz
      LaserScan s;
      s.stamp_s = 0.1 * k;
      s.angle_min_rad = degToRad(-135.0);
      s.angle_increment_rad = degToRad(270.0) / 199.0;
      s.range_min_m = 0.08;
      s.range_max_m = 10.0;
      for (int i = 0; i < 200; ++i) {
        // Ray from the origin at world angle a against the disc centred at (kDiscX, 0).
        const double a = heading + s.beamAngle(i);
        const double along = kDiscX * std::cos(a), off = kDiscX * std::sin(a);
        const double r = std::abs(off) < kDiscR && along > 0
                             ? along - std::sqrt(kDiscR * kDiscR - off * off)
                             : kInf;
        s.ranges.push_back(r);
      }
      const VelocityCommand c = w.decide(s);
      if (c.speed_m_s > 0.0) {
        drove = true;
        // The disc in the robot frame must lie outside the swept corridor (half width
        // radius + 0.15 m = 0.4 m by default) or behind.
        const double lateral = std::abs(kDiscX * std::sin(-heading));
        const double ahead = kDiscX * std::cos(-heading);
        EXPECT_TRUE(lateral > 0.4 - kDiscR || ahead < 0.0) << "seed " << seed;
        break;
      }
      const int sign = c.turn_rate_rad_s > 0 ? 1 : (c.turn_rate_rad_s < 0 ? -1 : 0);
      if (turn_sign != 0 && sign != 0) {
        EXPECT_EQ(sign, turn_sign) << "seed " << seed << " at " << k;
      }
      if (sign != 0) turn_sign = sign;
      heading += c.turn_rate_rad_s * 0.1;
    }
    EXPECT_TRUE(drove) << "seed " << seed;
  }
}

}  // namespace
}  // namespace marblebot
