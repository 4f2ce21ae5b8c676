// eval hough / distance: a trial's scoring against hand-computed truth and detections, the bin
// statistics (recall, precision, error means, NaN when empty), merging bins, the distance bins
// and the 1-8 m / 8-12 m rows.
#include "marblebot/eval/hough_experiment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

MarbleDetection detection(double u, double v, double radius_px, double range_m,
                          double bearing_rad) {
  MarbleDetection d;
  d.centre_u_px = u;
  d.centre_v_px = v;
  d.radius_px = radius_px;
  d.range_m = range_m;
  d.bearing_rad = bearing_rad;
  return d;
}

// A marble 5 m away at (100, 50) px, radius 10 px, straight ahead, fully in view.
MarbleTruth truthAhead() {
  MarbleTruth t;
  t.u = 100, t.v = 50, t.radius_px = 10, t.range_m = 5, t.bearing_rad = 0, t.in_view = true;
  return t;
}

TEST(HoughScoring, FirstCloseDetectionIsTheMarbleTheRestInvented) {
  DetectionBin bin;
  // 5 px off (3-4-5): exactly at the threshold max(3, 10 / 2) = 5, so it matches; the second,
  // exact one comes after the match and counts as invented.
  scoreTrial(truthAhead(), {detection(103, 54, 11, 5.5, 0.01), detection(100, 50, 10, 5, 0)}, bin);
  EXPECT_EQ(bin.trials, 1);
  EXPECT_EQ(bin.in_view, 1);
  EXPECT_EQ(bin.detections, 2);
  EXPECT_EQ(bin.true_detections, 1);
  EXPECT_EQ(bin.found_in_view, 1);
  EXPECT_EQ(bin.measured, 1);
  EXPECT_DOUBLE_EQ(bin.recall(), 100.0);
  EXPECT_DOUBLE_EQ(bin.precision(), 50.0);
  EXPECT_DOUBLE_EQ(bin.centre(), 5.0);
  EXPECT_DOUBLE_EQ(bin.centre_max, 5.0);
  EXPECT_NEAR(bin.radius(), 10.0, 1e-12);     // |11 - 10| / 10
  EXPECT_NEAR(bin.rangeMae(), 10.0, 1e-12);   // |5.5 - 5| / 5
  EXPECT_NEAR(bin.rangeBias(), 10.0, 1e-12);  // too far
  EXPECT_NEAR(bin.bearing(), 0.01 * 180.0 / kPi, 1e-12);
}

TEST(HoughScoring, FarDetectionIsInventedAndAMissLowersRecall) {
  DetectionBin bin;
  scoreTrial(truthAhead(), {detection(103, 54, 10, 4.5, -0.02)}, bin);  // found: bias -10 %
  MarbleTruth hidden = truthAhead();
  scoreTrial(hidden, {detection(120, 50, 10, 5, 0)}, bin);  // 20 px off: invented, a miss
  hidden.in_view = false;
  scoreTrial(hidden, {}, bin);  // not fully in view: no effect on recall
  EXPECT_EQ(bin.trials, 3);
  EXPECT_EQ(bin.in_view, 2);
  EXPECT_EQ(bin.detections, 2);
  EXPECT_EQ(bin.true_detections, 1);
  EXPECT_DOUBLE_EQ(bin.recall(), 50.0);
  EXPECT_DOUBLE_EQ(bin.precision(), 50.0);
  EXPECT_NEAR(bin.rangeMae(), 10.0, 1e-12);
  EXPECT_NEAR(bin.rangeBias(), -10.0, 1e-12);
  EXPECT_NEAR(bin.bearing_max, 0.02 * 180.0 / kPi, 1e-12);
}

TEST(HoughScoring, SmallMarblesKeepTheThreePixelFloor) {
  MarbleTruth t = truthAhead();
  t.radius_px = 4;  // half of it is 2 px, below the 3 px floor
  DetectionBin near_enough, too_far;
  scoreTrial(t, {detection(102.9, 50, 4, 5, 0)}, near_enough);
  scoreTrial(t, {detection(103.1, 50, 4, 5, 0)}, too_far);
  EXPECT_EQ(near_enough.true_detections, 1);
  EXPECT_EQ(too_far.true_detections, 0);
}

TEST(HoughBins, EmptyBinHasNoFigures) {
  const DetectionBin bin;
  EXPECT_TRUE(std::isnan(bin.recall()));
  EXPECT_TRUE(std::isnan(bin.precision()));
  EXPECT_TRUE(std::isnan(bin.centre()));
  EXPECT_TRUE(std::isnan(bin.rangeBias()));
}

TEST(HoughBins, AddSumsCountsAndKeepsMaxima) {
  DetectionBin a, b;
  a.trials = 2, a.in_view = 2, a.found_in_view = 1, a.measured = 1, a.centre_sum = 1.0;
  a.centre_max = 1.0, a.bearing_max = 0.3;
  b.trials = 3, b.in_view = 1, b.found_in_view = 1, b.measured = 2, b.centre_sum = 2.0;
  b.centre_max = 1.5, b.bearing_max = 0.1;
  a.add(b);
  EXPECT_EQ(a.trials, 5);
  EXPECT_EQ(a.in_view, 3);
  EXPECT_NEAR(a.recall(), 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.centre(), 1.0);  // 3 px over 3 matches
  EXPECT_DOUBLE_EQ(a.centre_max, 1.5);
  EXPECT_DOUBLE_EQ(a.bearing_max, 0.3);
}

TEST(HoughRows, BinsThenNearAndFarAggregates) {
  HoughExperimentOptions options;
  options.min_range_m = 1.0, options.max_range_m = 12.0, options.bin_m = 3.0;
  ASSERT_EQ(options.bins(), 4);  // 1-4, 4-7, 7-10, 10-12
  HoughResults results;
  results.noise_levels = {0.0, 4.0};
  results.bins.assign(2, std::vector<DetectionBin>(4));
  for (int n = 0; n < 2; ++n)
    for (int b = 0; b < 4; ++b) results.bins[n][b].trials = (n + 1) * (b + 1);
  const std::vector<HoughRow> rows = houghRows(results, options);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_DOUBLE_EQ(rows[2].from_m, 7.0);
  EXPECT_DOUBLE_EQ(rows[3].to_m, 12.0);  // the last bin is cut at the farthest range
  EXPECT_EQ(rows[4].bin.trials, 1 + 2);  // bins ending by 8 m: 1-4, 4-7
  EXPECT_DOUBLE_EQ(rows[4].to_m, 8.0);
  EXPECT_EQ(rows[5].bin.trials, 3 + 4);  // 7-10 ends beyond 8 m, so it is "far"
  EXPECT_DOUBLE_EQ(rows[5].from_m, 8.0);
  EXPECT_DOUBLE_EQ(rows[6].noise, 4.0);
  EXPECT_EQ(rows[11].bin.trials, 2 * (3 + 4));
}

TEST(HoughOptions, BinCountAndValidation) {
  HoughExperimentOptions options;
  EXPECT_EQ(options.bins(), 11);
  options.bin_m = 2.0;
  EXPECT_EQ(options.bins(), 6);  // 5.5 rounded up
  EXPECT_NO_THROW(options.validate());
  options.runs = 0;
  EXPECT_THROW(options.validate(), InputError);
  options.runs = 1, options.min_range_m = 0.5;
  EXPECT_THROW(options.validate(), InputError);
}

}  // namespace
}  // namespace marblebot::eval
