// Likelihood-field table against hand computation on grids with one thin and one thick wall.
#include "likelihood_field.h"

#include <gtest/gtest.h>

#include <cmath>

namespace marblebot::localization_detail {
namespace {

// 40 x 20 cells of 0.1 m, origin (0, 0); column 30 (x in [3.0, 3.1)) is a wall.
OccupancyGrid wallGrid() {
  OccupancyGrid grid(40, 20, 0.1, {0.0, 0.0});
  for (int row = 0; row < 20; ++row) grid.set({30, row}, CellState::kOccupied);
  return grid;
}

// The field as the localizer builds it: from the map's exact distance field.
LikelihoodField makeField(const OccupancyGrid& grid, double sigma, double z_hit, double z_rand) {
  const DistanceField to_wall(grid);
  return LikelihoodField(grid, signedCentreDistances(grid, to_wall), sigma, z_hit, z_rand);
}

double expectedLog(double d, double sigma, double z_hit, double z_rand) {
  return std::log(z_hit * std::exp(-d * d / (2 * sigma * sigma)) + z_rand);
}

TEST(LikelihoodField, CellValuesAreDistanceToTheWallSurface) {
  const double sigma = 0.2, z_hit = 0.8, z_rand = 0.2;
  const LikelihoodField field = makeField(wallGrid(), sigma, z_hit, z_rand);
  // Points in the middle rows (far from the grid's top and bottom edges, which count as walls
  // only 1 m away: keep |dx| < 0.9 m). The wall's surfaces are x = 3.0 and x = 3.1. Cell
  // corners (x = k * 0.1) hold the exact distance to the surface; between corners the table
  // interpolates linearly, so at a cell centre it is the mean of two corner values.
  for (int col : {22, 25, 28, 29}) {
    const double x = col * 0.1;
    const double d = (30 - col) * 0.1;  // corner to wall surface
    EXPECT_NEAR(field.logLikelihoodAt(x, 1.0), expectedLog(d, sigma, z_hit, z_rand), 1e-5) << col;
    const double centre =
        0.5 * (expectedLog(d, sigma, z_hit, z_rand) + expectedLog(d - 0.1, sigma, z_hit, z_rand));
    EXPECT_NEAR(field.logLikelihoodAt(x + 0.05, 1.0), centre, 1e-5) << col;
  }
  // On the wall's surface: a perfect hit; in its middle: half a cell (0.05 m) deep.
  EXPECT_NEAR(field.logLikelihoodAt(3.0, 1.0), expectedLog(0.0, sigma, z_hit, z_rand), 1e-6);
  EXPECT_NEAR(field.logLikelihoodAt(3.1, 1.0), expectedLog(0.0, sigma, z_hit, z_rand), 1e-6);
  // Its middle lies between two corners on its surfaces: interpolated, still a hit (a one-cell
  // wall has no inside to speak of).
  EXPECT_NEAR(field.logLikelihoodAt(3.05, 1.0), expectedLog(0.0, sigma, z_hit, z_rand), 1e-6);
  EXPECT_NEAR(field.logLikelihoodAt(-1.0, 1.0), std::log(z_rand), 1e-6);  // float table
  EXPECT_NEAR(field.logLikelihoodAt(1.0, 2.5), std::log(z_rand), 1e-6);
}

TEST(LikelihoodField, ScanScoreSumsBeamsInTheRobotFrame) {
  const double sigma = 0.2, z_hit = 0.8, z_rand = 0.2;
  const LikelihoodField field = makeField(wallGrid(), sigma, z_hit, z_rand);
  // Robot at (2.0, 1.0) facing +x: a beam 1.0 m ahead ends on the wall's surface; facing +y
  // (theta = pi/2), the robot-frame point (0, -1.0) is the same world point.
  const float ex[] = {1.0F, 0.5F}, ey[] = {0.0F, 0.0F};
  const double on_wall = expectedLog(0.0, sigma, z_hit, z_rand);
  const double mid = expectedLog(0.5, sigma, z_hit, z_rand);  // x = 2.5: a corner 0.5 m away
  EXPECT_NEAR(field.scoreScan(ex, ey, 2, 2.0, 1.0, 0.0), on_wall + mid, 1e-5);
  const float ex2[] = {0.0F}, ey2[] = {-1.0F};
  EXPECT_NEAR(field.scoreScan(ex2, ey2, 1, 2.0, 1.0, kPi / 2), on_wall, 1e-5);
  // A robot inside the wall explains nothing.
  EXPECT_NEAR(field.scoreScan(ex, ey, 2, 3.05, 1.0, 0.0), 2 * std::log(z_rand), 1e-6);
  // Endpoints beyond the grid are random measurements.
  const float far[] = {50.0F};
  const float zero[] = {0.0F};
  EXPECT_NEAR(field.scoreScan(far, zero, 1, 2.0, 1.0, 0.0), std::log(z_rand), 1e-6);
}

// A thick wall (columns 30-35, 0.6 m): an endpoint inside it scores by its depth, not as a hit
// (the textbook table's d = 0 there let poses slide into walls by their thickness).
TEST(LikelihoodField, EndpointsInsideAThickWallScoreByTheirDepth) {
  OccupancyGrid grid(40, 20, 0.1, {0.0, 0.0});
  for (int row = 0; row < 20; ++row)
    for (int col = 30; col < 36; ++col) grid.set({col, row}, CellState::kOccupied);
  const double sigma = 0.1, z_hit = 0.9, z_rand = 0.1;
  const LikelihoodField field = makeField(grid, sigma, z_hit, z_rand);
  for (double depth : {0.1, 0.2})  // corners 1 and 2 cells deep
    EXPECT_NEAR(field.logLikelihoodAt(3.0 + depth, 1.0), expectedLog(depth, sigma, z_hit, z_rand),
                1e-5)
        << depth;
  EXPECT_LT(field.logLikelihoodAt(3.2, 1.0), field.logLikelihoodAt(3.0, 1.0) - 0.5);
}

// The relocalization's fit measure: endpoints within a distance of a wall surface, counted by
// the threshold log-likelihood of that distance (hand geometry on the thin wall at x = 3.0).
TEST(LikelihoodField, CountsEndpointsNearAWall) {
  const double sigma = 0.2, z_hit = 0.8, z_rand = 0.2;
  const LikelihoodField field = makeField(wallGrid(), sigma, z_hit, z_rand);
  const float threshold = static_cast<float>(beamLogLikelihood(0.15, sigma, z_hit, z_rand));
  // Robot at (2.0, 1.0) facing +x: endpoints at x = 3.0 (on the surface), 2.9 (0.1 m off),
  // 2.8 (0.2 m), 2.5 (0.5 m) and one beyond the grid.
  const float ex[] = {1.0F, 0.9F, 0.8F, 0.5F, 50.0F}, ey[] = {0.0F, 0.0F, 0.0F, 0.0F, 0.0F};
  EXPECT_EQ(field.countAbove(ex, ey, 5, 2.0, 1.0, 0.0, threshold), 2);
  // The same scan seen from 0.3 m further back: every endpoint is 0.3 m or more off the wall.
  EXPECT_EQ(field.countAbove(ex, ey, 5, 1.7, 1.0, 0.0, threshold), 0);
  // From inside the wall nothing fits.
  EXPECT_EQ(field.countAbove(ex, ey, 5, 3.05, 1.0, 0.0, threshold), 0);
}

TEST(LikelihoodField, EmptyGridScoresEverythingAsRandom) {
  const LikelihoodField field = makeField(OccupancyGrid(), 0.1, 0.9, 0.1);
  const float ex[] = {1.0F}, ey[] = {0.0F};
  EXPECT_NEAR(field.scoreScan(ex, ey, 1, 0.0, 0.0, 0.0), std::log(0.1), 1e-12);
  EXPECT_FALSE(field.isFreeWorld(0.0, 0.0));
}

}  // namespace
}  // namespace marblebot::localization_detail
