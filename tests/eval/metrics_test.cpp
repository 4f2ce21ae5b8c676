// The experiments' metrics against hand computations.
#include "marblebot/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/eval/table.h"

namespace marblebot::eval {
namespace {

TEST(Metrics, RmsAndMeanOfHandPickedValues) {
  // sqrt((9 + 16) / 2) = sqrt(12.5); mean (3 + 4) / 2.
  EXPECT_DOUBLE_EQ(rms({3.0, 4.0}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(mean({3.0, 4.0}), 3.5);
  EXPECT_DOUBLE_EQ(rms({}), 0.0);
  EXPECT_DOUBLE_EQ(mean({}), 0.0);
}

TEST(Metrics, NearestRankPercentile) {
  // 10 values 1..10 (shuffled): the 95th percentile is the ceil(9.5) = 10th smallest, the
  // median the 5th, the 10th percentile the 1st.
  const std::vector<double> v{7, 3, 10, 1, 5, 9, 2, 8, 4, 6};
  EXPECT_DOUBLE_EQ(percentile(v, 0.95), 10.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
}

TEST(Metrics, NthSmallest) {
  EXPECT_FLOAT_EQ(nthSmallest({5.f, 1.f, 4.f, 2.f, 3.f}, 0), 1.f);
  EXPECT_FLOAT_EQ(nthSmallest({5.f, 1.f, 4.f, 2.f, 3.f}, 3), 4.f);
}

std::vector<ErrorSample> series(const std::vector<double>& errors_m, double dt_s) {
  std::vector<ErrorSample> s;
  for (std::size_t i = 0; i < errors_m.size(); ++i) s.push_back({i * dt_s, errors_m[i], 0, 0, 0});
  return s;
}

TEST(Metrics, ConvergenceNeedsTheBoundHeldLongEnough) {
  ConvergenceBound bound;
  bound.position_m = 0.25;
  bound.hold_s = 2.0;
  // 1 Hz: bad until t = 3, good at 3..4, bad at 5, good from 6 on (held 2 s at t = 8).
  const auto s = series({1, 1, 1, 0.1, 0.1, 0.9, 0.1, 0.1, 0.1, 0.1}, 1.0);
  EXPECT_DOUBLE_EQ(convergenceTime(s, 0.0, false, bound), 6.0);
  // From 6.5 s on: first good sample at 7, held to 9 (2 s): 7 - 6.5.
  EXPECT_DOUBLE_EQ(convergenceTime(s, 6.5, false, bound), 0.5);
  // Good at the very end but not yet held: still counts (the series ends).
  EXPECT_DOUBLE_EQ(convergenceTime(series({1, 1, 0.1}, 1.0), 0.0, false, bound), 2.0);
  EXPECT_DOUBLE_EQ(convergenceTime(series({1, 1, 1}, 1.0), 0.0, false, bound), -1.0);
}

TEST(Metrics, ConvergenceChecksTheHeadingWhenAsked) {
  ConvergenceBound bound;
  bound.hold_s = 1.0;
  std::vector<ErrorSample> s = series({0.1, 0.1, 0.1}, 1.0);
  s[0].pf_heading_deg = 20.0;  // position fine, heading off at t = 0
  EXPECT_DOUBLE_EQ(convergenceTime(s, 0.0, false, bound), 0.0);
  EXPECT_DOUBLE_EQ(convergenceTime(s, 0.0, true, bound), 1.0);
}

TEST(Metrics, CoverageCountsReachableCellsWithinTheRadius) {
  // 20 x 20 free cells of 0.5 m with a wall column at col 10 splitting it into two regions;
  // the left region (cols 0..9) is the largest... both are 10 x 20: the lower label wins.
  OccupancyGrid grid(21, 20, 0.5, {0.0, 0.0});
  for (int r = 0; r < 20; ++r) grid.set({10, r}, CellState::kOccupied);
  const DistanceField field(grid);
  const FreeRegions regions = findFreeRegions(grid, field, 0.0);
  CoverageCounter coverage(grid, regions, 1.0);
  EXPECT_EQ(coverage.reachableCells(), 200);
  // A point in the middle of the left region: radius 1 m = 2 cells; offsets with
  // dr^2 + dc^2 <= 4: 13 cells.
  const Point2 p = grid.cellCentre({4, 10});
  EXPECT_EQ(coverage.cover(p), 13);
  EXPECT_EQ(coverage.cover(p), 0);  // already covered
  EXPECT_DOUBLE_EQ(coverage.share(), 13.0 / 200.0);
  // A point in the right region covers nothing (not reachable).
  EXPECT_EQ(coverage.cover(grid.cellCentre({15, 10})), 0);
}

TEST(Metrics, StuckShareJudgesFullWindowsOnly) {
  StuckCounter stuck(2, 0.2);  // moved < 0.2 m over the last 2 samples
  stuck.add({0.0, 0.0});
  stuck.add({1.0, 0.0});
  EXPECT_EQ(stuck.judged(), 0u);
  stuck.add({1.1, 0.0});   // 1.1 m from 0: moving
  stuck.add({1.15, 0.0});  // 0.15 m from 1.0: stuck
  stuck.add({1.2, 0.0});   // 0.1 m from 1.1: stuck
  EXPECT_EQ(stuck.judged(), 3u);
  EXPECT_EQ(stuck.stuck(), 2u);
  EXPECT_DOUBLE_EQ(stuck.share(), 2.0 / 3.0);
}

TEST(Table, CsvAndMarkdown) {
  Table t({"a", "b"});
  t.add({"1", "x"});
  t.add({"2", "y"});
  EXPECT_EQ(t.csv(), "a,b\n1,x\n2,y\n");
  EXPECT_EQ(t.markdown(), "| a | b |\n| --- | --- |\n| 1 | x |\n| 2 | y |\n");
  EXPECT_ANY_THROW(t.add({"only one"}));
}

TEST(Table, Formatting) {
  EXPECT_EQ(format("%.3f", 1.23456), "1.235");
  EXPECT_EQ(fixedOrEmpty(2.5, 2), "2.50");
  EXPECT_EQ(fixedOrEmpty(NAN, 2), "");
}

}  // namespace
}  // namespace marblebot::eval
