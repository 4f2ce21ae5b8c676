// eval qlearning: choosing the best settings (first on ties), the shares in the summary and
// the Markdown table's rounding, against hand computations; the grids' validation.
#include "marblebot/eval/qlearning_experiment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

using ::testing::HasSubstr;

QlearningCell cell(double alpha, double marbles_k, double ratio, double optimal_marbles_k) {
  QlearningCell c;
  c.alpha = alpha, c.gamma = 0.85, c.epsilon = 0.1;
  c.marbles_k = marbles_k, c.ratio = ratio, c.ratio_min = ratio - 0.1;
  c.optimal_marbles_k = optimal_marbles_k;
  c.runs = 3;
  return c;
}

const std::vector<QlearningCell> kCells{cell(0.1, 3.0, 0.9, 4.0), cell(0.5, 3.5, 0.8, 5.0),
                                        cell(0.95, 3.5, 0.95, 4.5)};

TEST(QlearningBest, MostMarblesFirstOnTiesAndBestRatio) {
  const QlearningBest best = bestQlearningCells(kCells);
  EXPECT_EQ(best.by_marbles, &kCells[1]);  // 3.5 = 3.5: the first keeps it
  EXPECT_EQ(best.by_ratio, &kCells[2]);
  EXPECT_DOUBLE_EQ(best.best_possible_k, 5.0);
}

TEST(QlearningBest, NoCellsIsOurBug) {
  EXPECT_THROW(bestQlearningCells({}), InternalError);
}

TEST(QlearningSummary, SharesOfTheBestPossibleAndOfTheOptimum) {
  const std::string text = qlearningSummaryText(bestQlearningCells(kCells), 10);
  EXPECT_THAT(text, HasSubstr("first 10 moves (the seed's criterion): alpha 0.5, gamma 0.85, "
                              "epsilon 0.1: 3.50 marbles, 70.0% of the most"));  // 3.5 / 5
  EXPECT_THAT(text, HasSubstr("(5.00; an optimal policy"));
  EXPECT_THAT(text, HasSubstr("its return is 80.0% of the optimum"));
  EXPECT_THAT(text, HasSubstr("alpha 0.95, gamma 0.85, epsilon 0.1: 95.0% of the optimum (5.0% "
                              "short)"));
}

TEST(QlearningTable, MarkdownRowsRounded) {
  const std::string md = qlearningTableMarkdown({kCells[1]}, 10, "summary\n");
  EXPECT_THAT(md, HasSubstr("| alpha | gamma | epsilon | marbles in first 10 moves |"));
  EXPECT_THAT(md, HasSubstr("| 0.5 | 0.85 | 0.1 | 3.50 | 5.00 | 0.800, 0.700 |\n"));
  EXPECT_THAT(md, ::testing::EndsWith("\nsummary\n"));
}

TEST(QlearningOptions, GridsInRange) {
  QlearningSweepOptions o;
  EXPECT_NO_THROW(o.validate());
  o.epsilons = {0.0};  // no exploration is allowed
  EXPECT_NO_THROW(o.validate());
  o.alphas = {0.0};  // a learning rate of 0 learns nothing
  EXPECT_THROW(o.validate(), InputError);
  o.alphas = {0.5}, o.gammas = {};
  EXPECT_THROW(o.validate(), InputError);
  o.gammas = {0.5}, o.alpha_schedule = "sometimes";
  EXPECT_THROW(o.baseOptions(), InputError);
}

}  // namespace
}  // namespace marblebot::eval
