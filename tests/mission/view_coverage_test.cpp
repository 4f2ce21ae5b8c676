// The mission's view coverage (src/mission/view_coverage.h, issue #18): the least covering turn
// against a brute-force search over every turn plan on a 0.5-degree lattice, and what one
// camera frame covers in an empty room against the area of its fan computed by hand.
#include "view_coverage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace marblebot::mission_detail {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

// Counter-clockwise angle [0, 2 pi) of a bearing relative to the heading.
double ccwAngle(double bearing) {
  double a = std::fmod(bearing, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

// Whether turning left up to `left` and right up to `right` (both >= 0) brings `bearing`
// within half_fov of the camera's axis.
bool reached(double bearing, double left, double right, double half_fov) {
  const double a = ccwAngle(bearing);
  return a <= left + half_fov + 1e-9 || kTwoPi - a <= right + half_fov + 1e-9;
}

// Turning the plan's parts: the extents it reaches on each side of the start.
void extents(const CoveringTurn& t, double& left, double& right) {
  left = std::max({0.0, t.first_rad, t.first_rad + t.second_rad});
  right = std::max({0.0, -t.first_rad, -(t.first_rad + t.second_rad)});
}

TEST(ViewCoverage, TheCoveringTurnMatchesHandComputedCases) {
  const double half = degToRad(30.0);
  EXPECT_EQ(smallestCoveringTurn({degToRad(10.0), degToRad(-25.0)}, half).totalRad(), 0.0);
  // One bearing at +90: 60 deg to the left.
  CoveringTurn t = smallestCoveringTurn({degToRad(90.0)}, half);
  EXPECT_NEAR(t.first_rad, degToRad(60.0), 1e-12);
  EXPECT_EQ(t.second_rad, 0.0);
  // +90 and -90: 60 one way, then 120 back.
  t = smallestCoveringTurn({degToRad(90.0), degToRad(-90.0)}, half);
  EXPECT_NEAR(t.totalRad(), degToRad(180.0), 1e-12);
  EXPECT_NEAR(std::abs(t.first_rad), degToRad(60.0), 1e-12);
  // +170 and -170 (both behind): one way round, 160 deg, beats 140 + 280.
  t = smallestCoveringTurn({degToRad(170.0), degToRad(-170.0)}, half);
  EXPECT_NEAR(t.totalRad(), degToRad(160.0), 1e-12);
  EXPECT_EQ(t.second_rad, 0.0);
  // +100 and -40: the right side first (10 deg), then 80 back to the left: 10 + 80.
  t = smallestCoveringTurn({degToRad(100.0), degToRad(-40.0)}, half);
  EXPECT_NEAR(t.first_rad, degToRad(-10.0), 1e-12);
  EXPECT_NEAR(t.second_rad, degToRad(80.0), 1e-12);
}

TEST(ViewCoverage, TheCoveringTurnIsTheLeastOfEveryPlanOnALattice) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_int_distribution<int> count(1, 6);
  const double half = degToRad(26.0), step = degToRad(0.5);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<double> bearings(count(random));
    for (double& b : bearings) b = angle(random);
    const CoveringTurn t = smallestCoveringTurn(bearings, half);
    double left = 0, right = 0;
    extents(t, left, right);
    for (double b : bearings) EXPECT_TRUE(reached(b, left, right, half)) << "trial " << trial;
    // Brute force: every (left, right) on the lattice that reaches all, at its cost.
    double best = 1e9;
    for (double l = 0; l <= kTwoPi; l += step)
      for (double r = 0; r <= kTwoPi; r += step) {
        const double cost = l == 0 || r == 0 ? l + r : 2 * std::min(l, r) + std::max(l, r);
        if (cost >= best) continue;
        if (std::all_of(bearings.begin(), bearings.end(),
                        [&](double b) { return reached(b, l, r, half); }))
          best = cost;
      }
    EXPECT_LE(t.totalRad(), best + 1e-9) << "trial " << trial;
    EXPECT_GE(t.totalRad(), best - 3 * step) << "trial " << trial;
  }
}

// An empty 8 x 6 m room (the grid's border is its wall), 5 cm cells.
OccupancyGrid room() {
  return OccupancyGrid(160, 120, 0.05, {0.0, 0.0});
}

TEST(ViewCoverage, OneFrameCoversItsFanOfThePlacesAMarbleFits) {
  const OccupancyGrid grid = room();
  const DistanceField field(grid);
  ViewCoverageOptions o;
  o.range_m = 8.0;
  o.frame_range_m = 8.0;
  o.half_fov_rad = degToRad(26.0);
  o.marble_radius_m = 0.5;
  ViewCoverage coverage(grid, field, o);
  EXPECT_EQ(coverage.coveredShare(), 0.0);
  // From the centre looking along +x: the places (x, y in [0.5, 7.5] x [0.5, 5.5], 35 m^2) in
  // the fan form a triangle to x = 7.5, 3.5 m deep and 2 * 3.5 tan(26 deg) wide.
  coverage.markFrame({4.0, 3.0, 0.0});
  const double triangle = 3.5 * 3.5 * std::tan(o.half_fov_rad);
  EXPECT_NEAR(coverage.coveredShare(), triangle / 35.0, 0.01);
  // What is left in view from the centre is all outside the fan.
  const ViewFrom view = coverage.viewFrom({4.0, 3.0});
  const std::vector<double> unseen = coverage.unseenBearings(view);
  ASSERT_FALSE(unseen.empty());
  for (double b : unseen) EXPECT_GT(std::abs(b), o.half_fov_rad - degToRad(1.0));
  // Frames every 45 degrees round cover it all: nothing is left worth turning for.
  for (int k = 1; k < 8; ++k) coverage.markFrame({4.0, 3.0, k * kPi / 4});
  EXPECT_TRUE(coverage.unseenBearings(view).empty());
  EXPECT_GT(coverage.coveredShare(), 0.99);
}

}  // namespace
}  // namespace marblebot::mission_detail
