#include "marblebot/avoidance/lidar_sectors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace marblebot {
namespace {

// 11 beams over 100 deg: -50, -40, ..., +50 deg. Centre fraction 0.2 -> |angle| <= 10 deg,
// i.e. beams 4, 5, 6 (by hand).
LaserScan fanScan() {
  LaserScan s;
  s.angle_min_rad = degToRad(-50);
  s.angle_increment_rad = degToRad(10);
  s.range_max_m = 10;
  s.ranges.assign(11, 5.0);
  return s;
}

TEST(LidarSectors, ClosestRangePerSectorByAngle) {
  LaserScan s = fanScan();
  s.ranges[0] = 2.0;   // -50 deg: right
  s.ranges[3] = 1.5;   // -20 deg: right
  s.ranges[4] = 3.0;   // -10 deg: centre (boundary included)
  s.ranges[7] = 0.7;   // +20 deg: left
  s.ranges[10] = 4.0;  // +50 deg: left
  const SectorRanges r = extractSectors(s, 0.2, 10.0);
  EXPECT_DOUBLE_EQ(r.right_m, 1.5);
  EXPECT_DOUBLE_EQ(r.centre_m, 3.0);
  EXPECT_DOUBLE_EQ(r.left_m, 0.7);
}

TEST(LidarSectors, SanitisesInfinityNanAndNegative) {
  LaserScan s = fanScan();
  const double inf = std::numeric_limits<double>::infinity();
  s.ranges.assign(11, inf);
  s.ranges[5] = std::nan("");
  s.ranges[0] = -1.0;
  s.ranges[10] = 25.0;  // beyond the universe
  const SectorRanges r = extractSectors(s, 0.2, 10.0);
  EXPECT_DOUBLE_EQ(r.centre_m, 10.0);
  EXPECT_DOUBLE_EQ(r.right_m, 0.0);
  EXPECT_DOUBLE_EQ(r.left_m, 10.0);
  for (double v : {r.left_m, r.centre_m, r.right_m}) EXPECT_TRUE(std::isfinite(v));
}

TEST(LidarSectors, MostOpenBearingSumsAWindowOfBeams) {
  LaserScan s = fanScan();  // every beam 5 m
  s.ranges[9] = 9.0;        // +40 deg: the longest single beam, but at the fan's edge
  s.ranges[1] = s.ranges[2] = s.ranges[3] = 7.0;  // -40..-20 deg: the longest window of 3
  EXPECT_NEAR(mostOpenBearing(s, 1), degToRad(-30), 1e-12);
  EXPECT_NEAR(mostOpenBearing(s, 0), degToRad(40), 1e-12);
  // No return counts as range_max_m (10 m); the mount's heading is added.
  s.ranges[6] = s.ranges[7] = std::numeric_limits<double>::infinity();
  s.mount.theta = 0.5;
  // Windows at +10 and +20 deg both sum to 25 m (> 21): the first one wins.
  EXPECT_NEAR(mostOpenBearing(s, 1), degToRad(10) + 0.5, 1e-12);
  EXPECT_EQ(mostOpenBearing(s, 6), 0.0);  // 13 beams needed, 11 there
}

TEST(LidarSectors, EmptyScanReadsNothingNear) {
  LaserScan s;
  const SectorRanges r = extractSectors(s, 0.2, 10.0);
  EXPECT_DOUBLE_EQ(r.left_m, 10.0);
  EXPECT_DOUBLE_EQ(r.centre_m, 10.0);
  EXPECT_DOUBLE_EQ(r.right_m, 10.0);
}

TEST(LidarSectors, DefaultLidarCentreIsAFifthOfTheFieldOfView) {
  // 200 beams over 270 deg: the centre is |angle| <= 27 deg. Count the beams by hand.
  LaserScan s;
  s.angle_min_rad = degToRad(-135);
  s.angle_increment_rad = degToRad(270.0 / 199);
  s.ranges.assign(200, 9.0);
  int centre_beams = 0;
  for (std::size_t i = 0; i < 200; ++i)
    if (std::abs(s.beamAngle(i)) <= degToRad(27)) {
      s.ranges[i] = 1.0;
      ++centre_beams;
    }
  EXPECT_NEAR(centre_beams, 40, 1);  // 1/5 of 200
  const SectorRanges r = extractSectors(s, 0.2, 10.0);
  EXPECT_DOUBLE_EQ(r.centre_m, 1.0);
  EXPECT_DOUBLE_EQ(r.left_m, 9.0);
  EXPECT_DOUBLE_EQ(r.right_m, 9.0);
}

}  // namespace
}  // namespace marblebot
