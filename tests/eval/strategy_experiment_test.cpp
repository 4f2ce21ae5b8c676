// eval strategy: the ratios to the best tour, their means and maxima, and the counts of starts
// within 5 % (boundary included), against hand computations; the CSV line of a row.
#include "marblebot/eval/strategy_experiment.h"

#include <gtest/gtest.h>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

StrategyRow row(double tsp, double greedy, double best) {
  StrategyRow r;
  r.map = "a";
  r.nodes = 7;
  r.tsp = tsp, r.greedy = greedy, r.best = best;
  return r;
}

TEST(StrategySummary, MeansMaximaAndWithinFivePercent) {
  const std::vector<StrategyRow> rows{row(100, 120, 100), row(104, 105, 100), row(110, 100, 100)};
  const StrategySummary s = summarizeStrategy({&rows[0], &rows[1], &rows[2]});
  EXPECT_EQ(s.runs, 3u);
  EXPECT_EQ(s.nodes, 7);
  EXPECT_NEAR(s.tsp_mean, (1.0 + 1.04 + 1.10) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.tsp_max, 1.10);
  EXPECT_EQ(s.tsp_within, 2);  // 1.00 and 1.04
  EXPECT_NEAR(s.greedy_mean, (1.2 + 1.05 + 1.0) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.greedy_max, 1.2);
  EXPECT_EQ(s.greedy_within, 2);  // 1.05 counts: within means <= 1.05
}

TEST(StrategySummary, RatiosAreToTheBestOfTheRow) {
  const StrategyRow r = row(130, 117, 90);
  EXPECT_NEAR(r.tspRatio(), 130.0 / 90.0, 1e-12);
  const StrategySummary s = summarizeStrategy({&r});
  EXPECT_EQ(s.tsp_within, 0);
  EXPECT_EQ(s.greedy_within, 0);  // 1.3
  EXPECT_NEAR(s.greedy_max, 1.3, 1e-12);
}

TEST(StrategySummary, NoRows) {
  const StrategySummary s = summarizeStrategy({});
  EXPECT_EQ(s.runs, 0u);
  EXPECT_EQ(s.nodes, 0);
  EXPECT_EQ(s.tsp_within, 0);
}

TEST(StrategyCsv, OneLinePerRowWithRatios) {
  StrategyRow r = row(100, 120, 100);
  r.start = {1.5, 2.25};
  r.exact = true;
  EXPECT_EQ(strategyCsv({r}),
            "map,run,start_x,start_y,nodes,tsp_m,greedy_m,best_m,best_is_exact,tsp_ratio,"
            "greedy_ratio\na,0,1.500,2.250,7,100.000,120.000,100.000,1,1.00000,1.20000\n");
}

TEST(StrategyOptions, RunsInRange) {
  StrategyExperimentOptions o;
  EXPECT_NO_THROW(o.validate());
  o.runs = 0;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace marblebot::eval
