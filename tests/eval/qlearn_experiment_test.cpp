// qlearn: the episodes the greedy policy needs to reach 99 % of the optimum (first time, and
// for good) on hand-made learning curves; the learning-curve CSV; the options' ranges.
#include "marblebot/eval/qlearn_experiment.h"

#include <gtest/gtest.h>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

std::vector<learning::LearningCurvePoint> curve(const std::vector<double>& greedy_returns) {
  std::vector<learning::LearningCurvePoint> points;
  for (std::size_t i = 0; i < greedy_returns.size(); ++i) {
    learning::LearningCurvePoint p;
    p.episode = static_cast<int>(100 * (i + 1));
    p.greedy_return = greedy_returns[i];
    points.push_back(p);
  }
  return points;
}

TEST(EpisodesToReach, FirstTimeAndForGood) {
  const EpisodesToTarget reach = episodesToReach(curve({5, 9.9, 8, 9.95, 10}), 9.9);
  EXPECT_EQ(reach.first, 200);       // 9.9 reaches 9.9
  EXPECT_EQ(reach.stays_from, 400);  // 300 fell back
}

TEST(EpisodesToReach, FallingBackAtTheEndMeansNeverForGood) {
  const EpisodesToTarget reach = episodesToReach(curve({10, 10, 9}), 9.9);
  EXPECT_EQ(reach.first, 100);
  EXPECT_EQ(reach.stays_from, -1);
}

TEST(EpisodesToReach, Never) {
  const EpisodesToTarget reach = episodesToReach(curve({1, 2, 3}), 9.9);
  EXPECT_EQ(reach.first, -1);
  EXPECT_EQ(reach.stays_from, -1);
  EXPECT_EQ(episodesToReach({}, 1.0).first, -1);
}

TEST(LearningCurveCsv, OneLinePerPoint) {
  learning::LearningCurvePoint p;
  p.episode = 10, p.mean_return = 1.5, p.mean_marbles = 2, p.greedy_return = 3.25;
  p.epsilon = 0.5, p.alpha = 0.25;
  EXPECT_EQ(learningCurveCsv({p}),
            "episode,mean_return,mean_marbles,greedy_return,epsilon,alpha\n"
            "10,1.5,2,3.25,0.5,0.25\n");
}

TEST(QlearnOptions, EvaluationRanges) {
  QlearnOptions o;
  EXPECT_NO_THROW(o.validate());
  o.eval_episodes = 0;
  EXPECT_THROW(o.validate(), InputError);
  o.eval_episodes = 1, o.k_moves = 0;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace marblebot::eval
