// Likelihood-field table against hand computation on a grid with one wall column.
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

double expectedLog(double d, double sigma, double z_hit, double z_rand) {
  return std::log(z_hit * std::exp(-d * d / (2 * sigma * sigma)) + z_rand);
}

TEST(LikelihoodField, CellValuesAreDistanceToTheWallSurface) {
  const double sigma = 0.2, z_hit = 0.8, z_rand = 0.2;
  const LikelihoodField field(wallGrid(), sigma, z_hit, z_rand);
  // Points in the middle rows (far from the grid's top and bottom edges, which count as walls
  // only 1 m away: keep |dx| < 0.9 m). Cell centre x = col*0.1 + 0.05; the wall's left surface
  // is x = 3.0; the table uses the centre-to-centre distance minus half a cell.
  for (int col : {22, 25, 28, 29}) {
    const double x = col * 0.1 + 0.05;
    const double d = (30 - col) * 0.1 - 0.05;  // centre to wall surface
    EXPECT_NEAR(field.logLikelihoodAt(x, 1.05), expectedLog(d, sigma, z_hit, z_rand), 1e-5) << col;
  }
  EXPECT_NEAR(field.logLikelihoodAt(3.05, 1.05), expectedLog(0.0, sigma, z_hit, z_rand), 1e-6);
  EXPECT_NEAR(field.logLikelihoodAt(-1.0, 1.0), std::log(z_rand), 1e-12);
  EXPECT_NEAR(field.logLikelihoodAt(1.0, 2.5), std::log(z_rand), 1e-12);
}

TEST(LikelihoodField, ScanScoreSumsBeamsInTheRobotFrame) {
  const double sigma = 0.2, z_hit = 0.8, z_rand = 0.2;
  const LikelihoodField field(wallGrid(), sigma, z_hit, z_rand);
  // Robot at (2.0, 1.0) facing +x: a beam 1.02 m ahead ends on the wall (cell 30); facing +y
  // (theta = pi/2), the robot-frame point (0, -1.02) is the same world point.
  const float ex[] = {1.02F, 0.55F}, ey[] = {0.0F, 0.0F};
  const double on_wall = expectedLog(0.0, sigma, z_hit, z_rand);
  const double mid = expectedLog(0.45, sigma, z_hit, z_rand);  // x = 2.55: cell 25
  EXPECT_NEAR(field.scoreScan(ex, ey, 2, 2.0, 1.0, 0.0), on_wall + mid, 1e-5);
  const float ex2[] = {0.0F}, ey2[] = {-1.02F};
  EXPECT_NEAR(field.scoreScan(ex2, ey2, 1, 2.0, 1.0, kPi / 2), on_wall, 1e-5);
  // A robot inside the wall explains nothing.
  EXPECT_NEAR(field.scoreScan(ex, ey, 2, 3.05, 1.0, 0.0), 2 * std::log(z_rand), 1e-12);
  // Endpoints beyond the grid are random measurements.
  const float far[] = {50.0F};
  const float zero[] = {0.0F};
  EXPECT_NEAR(field.scoreScan(far, zero, 1, 2.0, 1.0, 0.0), std::log(z_rand), 1e-12);
}

TEST(LikelihoodField, EmptyGridScoresEverythingAsRandom) {
  const LikelihoodField field(OccupancyGrid(), 0.1, 0.9, 0.1);
  const float ex[] = {1.0F}, ey[] = {0.0F};
  EXPECT_NEAR(field.scoreScan(ex, ey, 1, 0.0, 0.0, 0.0), std::log(0.1), 1e-12);
  EXPECT_FALSE(field.isFreeWorld(0.0, 0.0));
}

}  // namespace
}  // namespace marblebot::localization_detail
