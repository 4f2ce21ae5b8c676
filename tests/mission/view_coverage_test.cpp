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

// The room with a thin pillar: one cell column at x = 3.0-3.05, y from 3.1 to 3.6.
OccupancyGrid roomWithPillar() {
  OccupancyGrid grid = room();
  for (double y = 3.125; y < 3.6; y += 0.05)
    grid.set(grid.worldToCell({3.025, y}), CellState::kOccupied);
  return grid;
}

// 8 m of range for views and frames, a 26-degree half field, marbles of radius 0.5 m.
ViewCoverageOptions fanOptions() {
  ViewCoverageOptions o;
  o.range_m = 8.0;
  o.frame_range_m = 8.0;
  o.half_fov_rad = degToRad(26.0);
  o.marble_radius_m = 0.5;
  return o;
}

TEST(ViewCoverage, OneFrameCoversItsFanOfThePlacesAMarbleFits) {
  const OccupancyGrid grid = room();
  const DistanceField field(grid);
  ViewCoverageOptions o = fanOptions();
  o.whole_marble = false;  // the centre's line of sight alone: the fan's area by hand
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

// With the whole marble asked, a place is covered when the points a marble radius to either
// side of it, across the line of sight, are in the fan and within range: counted here on a
// fine lattice from the geometry alone, against the rays' cells.
TEST(ViewCoverage, AWholeMarbleFrameCoversThePlacesWhoseBothSidesAreInTheFan) {
  const OccupancyGrid grid = room();
  const DistanceField field(grid);
  ViewCoverageOptions o = fanOptions();
  ViewCoverage coverage(grid, field, o);
  const Point2 camera{4.0, 3.0};
  coverage.markFrame({camera.x, camera.y, 0.0});
  const double r = o.marble_radius_m, step = 0.01;
  int inside = 0, all = 0;
  for (double x = 0.5 + step / 2; x < 7.5; x += step)
    for (double y = 0.5 + step / 2; y < 5.5; y += step) {
      ++all;
      const double dx = x - camera.x, dy = y - camera.y, d = std::hypot(dx, dy);
      if (d <= 0.0) continue;
      bool both = true;
      for (double side : {1.0, -1.0}) {
        const double lx = dx - side * dy / d * r, ly = dy + side * dx / d * r;
        both = both && std::abs(std::atan2(ly, lx)) <= o.half_fov_rad &&
               std::hypot(lx, ly) <= o.frame_range_m;
      }
      inside += both ? 1 : 0;
    }
  const double expected = static_cast<double>(inside) / all;
  EXPECT_NEAR(coverage.coveredShare(), expected, 0.01);
  // Narrower than the fan of the centres alone (the 35 m^2 triangle's share).
  EXPECT_LT(expected, 3.5 * 3.5 * std::tan(o.half_fov_rad) / 35.0 - 0.03);
  // Straight ahead is covered, a place at the fan's edge (its centre in it, one side out) not.
  EXPECT_TRUE(coverage.coveredAt({6.0, 3.0}));
  EXPECT_FALSE(coverage.coveredAt({6.0, 3.0 + 2.0 * std::tan(o.half_fov_rad) - 0.1}));
}

// A thin pillar hides one side of a marble whose centre the camera still sees: the centre's
// rule counts the place seen, the whole marble's does not (the detector's circle is broken
// there, and vision drops such a marble); a place beside with both sides clear is covered.
TEST(ViewCoverage, APillarHidingOneSideOfAMarbleLeavesItsPlaceUnseen) {
  const OccupancyGrid grid = roomWithPillar();
  // Camera at (1, 3) looking along +x, place at (5, 3): the line to its upper side (5, 3.5)
  // crosses x = 3 at y = 3.25, inside the pillar [3.1, 3.6]; the centre's line (y = 3) and
  // the lower side's (y = 2.75 at x = 3) pass below it.
  const DistanceField field(grid);
  ViewCoverageOptions o = fanOptions();
  const Pose2 camera{1.0, 3.0, 0.0};
  o.whole_marble = false;
  ViewCoverage centre_only(grid, field, o);
  centre_only.markFrame(camera);
  EXPECT_TRUE(centre_only.coveredAt({5.0, 3.0}));
  o.whole_marble = true;
  ViewCoverage whole(grid, field, o);
  whole.markFrame(camera);
  EXPECT_FALSE(whole.coveredAt({5.0, 3.0}));
  EXPECT_TRUE(whole.coveredAt({5.0, 2.4}));  // below: both sides' lines pass under the pillar
  // Nor is the place in the view from there: no frame from (1, 3) could cover it.
  const auto inView = [&](ViewCoverage& coverage, Point2 place) {
    const ViewFrom view = coverage.viewFrom({camera.x, camera.y});
    const std::uint32_t cell =
        static_cast<std::uint32_t>(grid.worldToCell(place).row) * grid.cols() +
        static_cast<std::uint32_t>(grid.worldToCell(place).col);
    return std::find(view.places.begin(), view.places.end(), cell) != view.places.end();
  };
  EXPECT_TRUE(inView(centre_only, {5.0, 3.0}));
  EXPECT_FALSE(inView(whole, {5.0, 3.0}));
  EXPECT_TRUE(inView(whole, {5.0, 2.4}));
}

// At a view, the places a frame had wholly in its field are dropped from the view: those left
// unseen are hidden from there (here behind a marble still to fetch at (3, 3), whose shadow the
// frame does not cover), and a turn back to them would be in vain (the view turn replanned
// after every frame turned back and forth for them until its cap).
TEST(ViewCoverage, AFramedPlaceIsDroppedFromTheViewWhetherCoveredOrHidden) {
  const OccupancyGrid grid = room();
  const DistanceField field(grid);
  ViewCoverage coverage(grid, field, fanOptions());
  const Pose2 camera{1.0, 3.0, 0.0};
  ViewFrom view = coverage.viewFrom({camera.x, camera.y});
  coverage.markFrame(camera, {{3.0, 3.0}});
  // The places behind the marble are still unseen, and straight ahead.
  const auto ahead = [&](const std::vector<double>& bearings) {
    return std::count_if(bearings.begin(), bearings.end(),
                         [](double b) { return std::abs(b) < degToRad(10.0); });
  };
  EXPECT_FALSE(coverage.coveredAt({5.0, 3.0}));
  EXPECT_GT(ahead(coverage.unseenBearings(view)), 0);
  const std::size_t before = view.places.size();
  coverage.dropFramed(view, camera);
  EXPECT_LT(view.places.size(), before);
  EXPECT_EQ(ahead(coverage.unseenBearings(view)), 0);
  // Outside the fan nothing was dropped: the rest of the room is still unseen.
  const std::vector<double> unseen = coverage.unseenBearings(view);
  EXPECT_TRUE(std::any_of(unseen.begin(), unseen.end(),
                          [](double b) { return std::abs(b) > degToRad(35.0); }));
}

}  // namespace
}  // namespace marblebot::mission_detail
