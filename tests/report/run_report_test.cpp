// The streamed outputs of a run (issue #17): trajectory rows written as the run goes are the
// rows written at the end, and the overview drawn from OverviewPath is the one drawn from the
// samples, byte for byte, from a fraction of their memory.
#include "marblebot/report/run_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace marblebot {
namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A path over a 40 x 30 m map: a slow spiral with a stop, a teleport (a kidnapping) and an
// estimate that leaves the map (odometry drift), so every kind of step is drawn.
std::vector<TrajectorySample> spiral(int n) {
  std::vector<TrajectorySample> samples;
  for (int i = 0; i < n; ++i) {
    TrajectorySample s;
    s.t_s = 0.1 * i;
    const double a = 0.002 * i, r = 2.0 + 0.0004 * i;
    const int moving = (i / 500) % 3 == 2 ? 0 : 1;  // every third stretch stands still
    s.truth = {20.0 + moving * r * std::cos(a), 15.0 + moving * r * std::sin(a), a};
    if (i == n / 2) s.truth = {3.0, 27.0, 0.0};
    s.estimate = {s.truth.x + 0.001 * i, s.truth.y - 0.0005 * i, a};
    s.odometry = s.estimate;
    s.speed_m_s = 0.5;
    s.turn_rate_rad_s = -0.25;
    samples.push_back(s);
  }
  return samples;
}

class RunReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "marblebot-report-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    tmp_ = pattern;
  }
  void TearDown() override { fs::remove_all(tmp_); }
  fs::path tmp_;
};

TEST_F(RunReportTest, OneRowHasTheDocumentedFormat) {
  TrajectorySample s;
  s.t_s = 1.25;
  s.truth = {1.0, -2.5, 0.5};
  s.estimate = {1.000004, -2.5, 0.5};
  s.odometry = {0.0, 0.0, -3.0};
  s.speed_m_s = 0.3;
  s.turn_rate_rad_s = 0.1;
  EXPECT_EQ(trajectoryCsvRow(s),
            "1.250,1.00000,-2.50000,0.500000,1.00000,-2.50000,0.500000,0.00000,0.00000,"
            "-3.000000,0.30000,0.100000\n");
  // sin(0.25) = 0.2474040, cos(0.25) = 0.9689124
  EXPECT_EQ(tumRow(s, false), "1.250 1.00000 -2.50000 0 0 0 0.2474040 0.9689124\n");
}

TEST_F(RunReportTest, StreamedFilesEqualTheFilesWrittenAtTheEnd) {
  const std::vector<TrajectorySample> samples = spiral(3000);
  TrajectoryFiles files((tmp_ / "t.csv").string(), (tmp_ / "g.tum").string(),
                        (tmp_ / "e.tum").string());
  for (const auto& s : samples) files.add(s);
  files.close();
  EXPECT_EQ(readFile(tmp_ / "t.csv"), trajectoryCsv(samples));
  EXPECT_EQ(readFile(tmp_ / "g.tum"), tumTrajectory(samples, false));
  EXPECT_EQ(readFile(tmp_ / "e.tum"), tumTrajectory(samples, true));
  const std::string csv = readFile(tmp_ / "t.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3001);
}

TEST_F(RunReportTest, OverviewFromThePathIsTheOverviewFromTheSamples) {
  const OccupancyGrid grid(800, 600, 0.05, {0.0, 0.0}, CellState::kFree);
  const std::vector<TrajectorySample> samples = spiral(20000);
  constexpr int kMaxPx = 1200;
  OverviewPath path(grid, kMaxPx);
  for (const auto& s : samples) path.add(s);
  const std::vector<MarbleRecord> marbles;
  const std::vector<Point2> collisions;
  OverviewContent content;
  content.grid = &grid;
  content.marbles = &marbles;
  content.collisions = &collisions;
  content.title = "test";
  content.trajectory = &samples;
  writeOverviewPng(content, kMaxPx, (tmp_ / "samples.png").string());
  content.trajectory = nullptr;
  content.path = &path;
  writeOverviewPng(content, kMaxPx, (tmp_ / "path.png").string());
  const std::string a = readFile(tmp_ / "samples.png"), b = readFile(tmp_ / "path.png");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the streamed path draws another picture";
  // Small steps take 2 bytes a point and path: 20000 samples, two paths.
  EXPECT_LT(path.bytes(), 20000u * 2 * 2 * 2) << "capacity of the kept steps";
  EXPECT_EQ(path.size(), samples.size());
  EXPECT_EQ(path.pixels(false).size(), samples.size());
}

// Issue #19's "every closed door handled with an event": found by the mission, or out of the
// robot's reach with the mission's nodes beside it skipped (each skip is an event); a door the
// robot could reach and did not find is not handled, whatever was skipped near it.
TEST(ClosedDoorRecord, HandledWhenFoundOrShutOffWithThePartBehindItSkipped) {
  using Door = RunSummary::ClosedDoorRecord;
  Door found;
  found.found = true;
  EXPECT_TRUE(found.handled());
  Door shut_off;
  shut_off.reachable = false;
  shut_off.skipped_node_m = 2.0;
  EXPECT_TRUE(shut_off.handled());
  Door nothing_skipped = shut_off;
  nothing_skipped.skipped_node_m = -1.0;
  EXPECT_FALSE(nothing_skipped.handled());
  Door skipped_far = shut_off;
  skipped_far.skipped_node_m = Door::kSkippedNodeNearM + 0.5;
  EXPECT_FALSE(skipped_far.handled());
  Door missed = shut_off;
  missed.reachable = true;
  EXPECT_FALSE(missed.handled());
}

}  // namespace
}  // namespace marblebot
