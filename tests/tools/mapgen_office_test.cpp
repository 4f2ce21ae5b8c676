// marblebot-mapgen office and scan: one seed gives the same bytes, seeds differ, and every
// generated plan (seeds 1-10, plain and scan-like) loads with the project's map loader, keeps
// its free space for the robot in one region holding >= 90% of the plan's floor, and starts
// with >= 0.6 m clearance; scan-like plans have unknown around the building, a non-zero
// origin, grey walls and clutter. Each test generates the maps it reads (once per process).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "marblebot/map/occupancy_grid.h"

namespace fs = std::filesystem;

namespace {

constexpr int kSeeds = 10;                // seeds 1..kSeeds
constexpr double kRobotClearance = 0.30;  // m to wall surfaces: radius 0.25 + margin 0.05
constexpr double kStartClearance = 0.60;  // m
constexpr double kOneRegion = 0.999;      // of the robot's free space in one region (slivers aside)
constexpr double kFloorReached = 0.90;    // of the plan's free floor the robot can sweep
constexpr unsigned char kUnknownGrey = 205;

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string generator() {
  return std::string("'") + MAPGEN_BINARY + "'";
}

fs::path suiteDir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("marblebot_mapgen_office_" + std::to_string(::getpid()));
  return dir;
}

std::string readBytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

std::string plainName(int seed) {
  return "office_" + std::to_string(seed);
}
std::string scanName(int seed) {
  return "office_" + std::to_string(seed) + "_scan";
}

std::string quoted(const fs::path& path) {
  std::string text = "'";
  text += path.string();
  text += '\'';
  return text;
}

// DIR/NAME.yaml of office_SEED (or office_SEED_scan) in the suite's folder, generated once.
fs::path office(int seed, bool scan = false) {
  const std::string name = scan ? scanName(seed) : plainName(seed);
  const fs::path yaml = suiteDir() / (name + ".yaml");
  if (!fs::exists(yaml)) {
    const std::string flags = " office --seed " + std::to_string(seed) + (scan ? " --scan" : "");
    EXPECT_EQ(run(generator() + flags + " --out " + quoted(suiteDir()) + " >/dev/null"), 0);
  }
  return yaml;
}

fs::path withPng(const fs::path& yaml) {
  return fs::path(yaml).replace_extension(".png");
}

// The suite's folder exists for the process (ctest runs every test in a process of its own,
// so each test generates the maps it reads, once per process).
class SuiteFolder : public testing::Environment {
 public:
  void SetUp() override {
    fs::remove_all(suiteDir());
    fs::create_directories(suiteDir());
  }
  void TearDown() override { fs::remove_all(suiteDir()); }
};

const testing::Environment* const kEnvironment = testing::AddGlobalTestEnvironment(new SuiteFolder);

// --- analysis on the loaded grid ---------------------------------------------------------

cv::Mat freeMask(const marblebot::OccupancyGrid& grid) {
  cv::Mat mask(grid.rows(), grid.cols(), CV_8UC1);
  for (int row = 0; row < grid.rows(); ++row) {
    for (int col = 0; col < grid.cols(); ++col) {
      mask.at<unsigned char>(row, col) = grid.isFree({col, row}) ? 255 : 0;
    }
  }
  return mask;
}

// Metres from every free cell's centre to the nearest non-free cell's surface.
cv::Mat surfaceClearance(const cv::Mat& free, double resolution) {
  cv::Mat distance;
  cv::distanceTransform(free, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return (distance - 0.5) * resolution;
}

cv::Mat largestComponent(const cv::Mat& mask) {
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4);
  int best = 0;
  for (int label = 1; label < n; ++label) {
    if (best == 0 ||
        stats.at<int>(label, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) {
      best = label;
    }
  }
  if (best == 0) return cv::Mat::zeros(mask.size(), CV_8UC1);
  return labels == best;
}

struct Analysis {
  marblebot::LoadedMap map;
  cv::Mat free;
  cv::Mat clearance_m;
  cv::Mat main;  // the largest region where the robot fits
  int fit_cells = 0;
  int main_cells = 0;
  int free_cells = 0;
  int swept_cells = 0;  // free cells the robot's disc covers from the main region
};

Analysis analyse(const fs::path& yaml) {
  Analysis a;
  a.map = marblebot::loadMap(yaml.string());
  const double res = a.map.grid.resolution();
  a.free = freeMask(a.map.grid);
  a.clearance_m = surfaceClearance(a.free, res);
  const cv::Mat fits = (a.clearance_m >= kRobotClearance) & a.free;
  a.main = largestComponent(fits);
  a.fit_cells = cv::countNonZero(fits);
  a.main_cells = cv::countNonZero(a.main);
  a.free_cells = cv::countNonZero(a.free);
  cv::Mat to_main;
  cv::distanceTransform(a.main == 0, to_main, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  a.swept_cells = cv::countNonZero((to_main <= kRobotClearance / res + 1.0) & a.free);
  return a;
}

void expectStartInTheOpen(const Analysis& a) {
  ASSERT_TRUE(a.map.start_pose.has_value());
  const marblebot::Pose2& s = *a.map.start_pose;
  const marblebot::CellIndex c = a.map.grid.worldToCell({s.x, s.y});
  ASSERT_TRUE(a.map.grid.isFree(c)) << "start (" << s.x << ", " << s.y << ") not free";
  EXPECT_GE(a.clearance_m.at<float>(c.row, c.col), kStartClearance);
  EXPECT_TRUE(a.main.at<unsigned char>(c.row, c.col)) << "start outside the main region";
  EXPECT_GT(s.theta, -3.14159266);
  EXPECT_LE(s.theta, 3.14159266);
}

// Room cores: free space with >= kRoomCoreClearance, in pieces of >= kMinCoreArea. Every one
// must lie in the main region (a room cut off by a closed door would not).
int coresOutsideTheMainRegion(const Analysis& a) {
  constexpr double kRoomCoreClearance = 0.5;  // m
  constexpr double kMinCoreArea = 1.0;        // m^2
  const double res = a.map.grid.resolution();
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const cv::Mat cores = (a.clearance_m >= kRoomCoreClearance) & a.free;
  const int n = cv::connectedComponentsWithStats(cores, labels, stats, centroids, 4);
  int outside = 0;
  for (int label = 1; label < n; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) * res * res < kMinCoreArea) continue;
    outside += cv::countNonZero((labels == label) & a.main) == 0;
  }
  return outside;
}

void expectOneRegion(const Analysis& a, int floor_cells) {
  ASSERT_GT(a.fit_cells, 0);
  EXPECT_GE(a.main_cells, kOneRegion * a.fit_cells) << "the robot's free space falls apart";
  EXPECT_GE(a.swept_cells, kFloorReached * floor_cells) << "floor the robot cannot reach";
  EXPECT_EQ(coresOutsideTheMainRegion(a), 0) << "rooms the robot cannot reach";
}

// Every border cell is unknown (a margin around the building) and the origin is not zero.
void expectScanFrame(const Analysis& a, const cv::Mat& png) {
  const marblebot::OccupancyGrid& g = a.map.grid;
  EXPECT_NE(g.origin().x, 0.0);
  EXPECT_NE(g.origin().y, 0.0);
  int border = 0;
  int unknown = 0;
  for (int col = 0; col < g.cols(); ++col) {
    for (int row : {0, g.rows() - 1}) {
      ++border;
      unknown += (g.at({col, row}) == marblebot::CellState::kUnknown) ? 1 : 0;
      unknown += (png.at<unsigned char>(row, col) == kUnknownGrey) ? 0 : -1;
    }
  }
  for (int row = 0; row < g.rows(); ++row) {
    for (int col : {0, g.cols() - 1}) {
      ++border;
      unknown += (g.at({col, row}) == marblebot::CellState::kUnknown) ? 1 : 0;
      unknown += (png.at<unsigned char>(row, col) == kUnknownGrey) ? 0 : -1;
    }
  }
  EXPECT_EQ(unknown, border) << "border cells that are not unknown grey 205";
}

// Scan texture: wall greys (occupied, not 0), and clutter specks (occupied blobs of 1-3 px).
void expectScanTexture(const cv::Mat& png) {
  const int grey_walls = cv::countNonZero((png > 0) & (png < 89));
  EXPECT_GT(grey_walls, 100) << "no grey levels in walls";
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(png < 89, labels, stats, centroids, 8);
  int specks = 0;
  for (int label = 1; label < n; ++label) specks += stats.at<int>(label, cv::CC_STAT_AREA) <= 3;
  EXPECT_GE(specks, 20) << "no clutter specks";
}

class OfficePlanTest : public testing::TestWithParam<int> {};
class OfficeScanTest : public testing::TestWithParam<int> {};

TEST_P(OfficePlanTest, IsAnOfficeFloorTheRobotCovers) {
  const fs::path yaml = office(GetParam());
  const Analysis a = analyse(yaml);
  const marblebot::OccupancyGrid& grid = a.map.grid;
  EXPECT_DOUBLE_EQ(grid.resolution(), 0.05);
  EXPECT_EQ(grid.origin().x, 0.0);
  EXPECT_EQ(grid.origin().y, 0.0);
  EXPECT_GE(grid.widthMetres(), 30.0);
  EXPECT_LE(grid.widthMetres(), 80.0);
  EXPECT_GE(grid.heightMetres(), 20.0);
  EXPECT_LE(grid.heightMetres(), 50.0);
  const cv::Mat png = cv::imread(withPng(yaml).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero((png == 254) | (png == 0)), static_cast<int>(png.total()))
      << "grey levels other than free 254 and wall 0";
  RecordProperty("main_fraction", std::to_string(double(a.main_cells) / a.fit_cells));
  RecordProperty("swept_fraction", std::to_string(double(a.swept_cells) / a.free_cells));
  expectOneRegion(a, a.free_cells);
  expectStartInTheOpen(a);
}

TEST_P(OfficeScanTest, IsScanLikeAroundAReachablePlan) {
  const Analysis plain = analyse(office(GetParam()));
  const fs::path yaml = office(GetParam(), true);
  const Analysis a = analyse(yaml);
  const cv::Mat png = cv::imread(withPng(yaml).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_8UC1);
  EXPECT_DOUBLE_EQ(a.map.grid.resolution(), 0.05);
  RecordProperty("main_fraction", std::to_string(double(a.main_cells) / a.fit_cells));
  RecordProperty("swept_of_plan", std::to_string(double(a.swept_cells) / plain.free_cells));
  expectOneRegion(a, plain.free_cells);  // the scan's robot region holds 90% of the plan floor
  expectStartInTheOpen(a);
  expectScanFrame(a, png);
  expectScanTexture(png);
}

INSTANTIATE_TEST_SUITE_P(mapgen, OfficePlanTest, testing::Range(1, kSeeds + 1));
INSTANTIATE_TEST_SUITE_P(mapgen, OfficeScanTest, testing::Range(1, kSeeds + 1));

TEST(mapgen, BigworldAsAScanStaysReachable) {
  const fs::path bigworld = fs::path(MARBLEBOT_SOURCE_DIR) / "maps" / "bigworld.yaml";
  ASSERT_EQ(run(generator() + " scan --in " + quoted(bigworld) +
                " --seed 4 --name bigworld_scan --out " + quoted(suiteDir()) + " >/dev/null"),
            0);
  const Analysis plan = analyse(bigworld);
  const Analysis a = analyse(suiteDir() / "bigworld_scan.yaml");
  const cv::Mat png = cv::imread((suiteDir() / "bigworld_scan.png").string(), cv::IMREAD_UNCHANGED);
  expectOneRegion(a, plan.free_cells);
  expectStartInTheOpen(a);
  expectScanFrame(a, png);
  expectScanTexture(png);
}

// Two 5 x 6 m rooms joined by a 0.7 m door in a 0.1 m wall: the robot (0.6 m with its
// margin) just fits through. Rendered as a scan, the door must stay open for it.
void writeNarrowDoorPlan(const fs::path& dir) {
  constexpr int kWidth = 200;  // px, 10 m
  constexpr int kHeight = 120;
  cv::Mat plan(kHeight, kWidth, CV_8UC1, cv::Scalar(254));
  cv::rectangle(plan, cv::Rect(0, 0, kWidth, kHeight), cv::Scalar(0), 4);
  plan(cv::Rect(99, 0, 2, kHeight)).setTo(0);
  plan(cv::Rect(99, 53, 2, 14)).setTo(254);  // the door, 14 px
  fs::create_directories(dir);
  cv::imwrite((dir / "narrow_door.png").string(), plan);
  std::ofstream(dir / "narrow_door.yaml")
      << "image: narrow_door.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\nstart: [2.5, 3.0, 0.0]\n";
}

TEST(mapgen, ScanKeepsANarrowDoorOpen) {
  const fs::path dir = suiteDir() / "narrow";
  writeNarrowDoorPlan(dir);
  const Analysis plan = analyse(dir / "narrow_door.yaml");
  ASSERT_EQ(coresOutsideTheMainRegion(plan), 0) << "the test plan itself is not passable";
  for (int seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::string name = "narrow_scan_" + std::to_string(seed);
    ASSERT_EQ(
        run(generator() + " scan --in " + quoted(dir / "narrow_door.yaml") + " --seed " +
            std::to_string(seed) + " --name " + name + " --out " + quoted(dir) + " >/dev/null"),
        0);
    const Analysis a = analyse(dir / (name + ".yaml"));
    expectOneRegion(a, plan.free_cells);
    expectStartInTheOpen(a);
  }
}

TEST(mapgen, SameSeedGivesTheSameBytes) {
  const fs::path again = suiteDir() / "again";
  const std::string out = " --out " + quoted(again) + " >/dev/null";
  office(3);
  office(3, true);
  ASSERT_EQ(run(generator() + " office --seed 3" + out), 0);
  ASSERT_EQ(run(generator() + " office --seed 3 --scan" + out), 0);
  for (const std::string& name : {plainName(3), scanName(3)}) {
    for (const std::string ext : {".png", ".yaml"}) {
      SCOPED_TRACE(name + ext);
      const std::string first = readBytes(suiteDir() / (name + ext));
      EXPECT_FALSE(first.empty());
      EXPECT_EQ(first, readBytes(again / (name + ext)));
    }
  }
}

// Seeds 1-4 pairwise: different footprints, or at least 5% of the pixels differ.
TEST(mapgen, SeedsGiveDifferentPlans) {
  constexpr int kCompared = 4;
  std::vector<cv::Mat> plans;
  for (int s = 1; s <= kCompared; ++s) {
    plans.push_back(cv::imread(withPng(office(s)).string(), cv::IMREAD_UNCHANGED));
    ASSERT_FALSE(plans.back().empty());
  }
  for (int i = 0; i < kCompared; ++i) {
    for (int j = i + 1; j < kCompared; ++j) {
      const cv::Mat& a = plans[i];
      const cv::Mat& b = plans[j];
      const bool differ = a.size() != b.size() || cv::countNonZero(a != b) > 0.05 * a.total();
      EXPECT_TRUE(differ) << "seeds " << i + 1 << " and " << j + 1 << " give the same plan";
    }
  }
}

TEST(mapgen, OfficeAndScanBadUsageExitsWithTwo) {
  const std::string quiet = " 2>/dev/null";
  const std::string out = " --out " + quoted(suiteDir() / "bad");
  EXPECT_EQ(run(generator() + " office" + out + quiet), 2);           // no seed
  EXPECT_EQ(run(generator() + " office --seed x" + out + quiet), 2);  // bad seed
  EXPECT_EQ(run(generator() + " office --seed 1 --size 5x5" + out + quiet), 2);
  EXPECT_EQ(run(generator() + " office --seed 1 --bogus 1" + out + quiet), 2);
  EXPECT_EQ(run(generator() + " scan --seed 1" + out + quiet), 2);  // no --in
  EXPECT_EQ(run(generator() + " scan --in /no/such.yaml --seed 1" + out + quiet), 2);
}

TEST(mapgen, OfficeHonoursSizeAndName) {
  const fs::path dir = suiteDir() / "sized";
  ASSERT_EQ(run(generator() + " office --seed 5 --size 24x36 --name tall --out " + quoted(dir) +
                " >/dev/null"),
            0);
  const Analysis a = analyse(dir / "tall.yaml");
  EXPECT_DOUBLE_EQ(a.map.grid.widthMetres(), 24.0);
  EXPECT_DOUBLE_EQ(a.map.grid.heightMetres(), 36.0);
  expectOneRegion(a, a.free_cells);
  expectStartInTheOpen(a);
}

// Issue #19: --glass-share marks room walls as glass in a second image named by the YAML; the
// plan itself is the same, glass lies only on its walls (never the outer wall), a scan keeps
// glass only where it is not free, and share 0 writes exactly what no option writes.
TEST(mapgen, GlassShareMarksRoomWallsWithoutChangingThePlan) {
  const fs::path dir = suiteDir() / "glass";
  const std::string out = " --out " + quoted(dir) + " >/dev/null";
  ASSERT_EQ(run(generator() + " office --seed 2 --glass-share 0 --name zero" + out), 0);
  EXPECT_EQ(readBytes(dir / "zero.png"), readBytes(withPng(office(2))));
  EXPECT_EQ(readBytes(dir / "zero.yaml").find("glass_image"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "zero_glass.png"));

  ASSERT_EQ(run(generator() + " office --seed 2 --glass-share 0.3 --name g" + out), 0);
  EXPECT_EQ(readBytes(dir / "g.png"), readBytes(withPng(office(2))));
  EXPECT_NE(readBytes(dir / "g.yaml").find("glass_image: g_glass.png"), std::string::npos);
  const marblebot::LoadedMap map = marblebot::loadMap((dir / "g.yaml").string());
  const cv::Mat plan = cv::imread((dir / "g.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(plan.rows, map.grid.rows());
  EXPECT_GT(map.glass.glassCellCount(), 1000);
  int on_wall = 0, on_border = 0;
  for (int row = 0; row < plan.rows; ++row)
    for (int col = 0; col < plan.cols; ++col) {
      if (!map.glass.isGlass({col, row})) continue;
      on_wall += plan.at<unsigned char>(row, col) == 0;
      on_border += row < 2 || col < 2 || row >= plan.rows - 2 || col >= plan.cols - 2;
    }
  EXPECT_EQ(on_wall, map.glass.glassCellCount());
  EXPECT_EQ(on_border, 0);

  ASSERT_EQ(run(generator() + " office --seed 2 --scan --glass-share 0.3 --name gs" + out), 0);
  const marblebot::LoadedMap scan = marblebot::loadMap((dir / "gs.yaml").string());
  const cv::Mat scan_image = cv::imread((dir / "gs.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_GT(scan.glass.glassCellCount(), 1000);
  int on_free = 0;
  for (int row = 0; row < scan_image.rows; ++row)
    for (int col = 0; col < scan_image.cols; ++col)
      on_free += scan.glass.isGlass({col, row}) && scan_image.at<unsigned char>(row, col) == 254;
  EXPECT_EQ(on_free, 0);
  const Analysis a = analyse(dir / "gs.yaml");
  expectOneRegion(a, a.free_cells);

  const std::string quiet = " 2>/dev/null";
  EXPECT_EQ(run(generator() + " office --seed 1 --glass-share 1.5 --out " + quoted(dir) + quiet),
            2);
  EXPECT_EQ(run(generator() + " office --seed 1 --glass-share x --out " + quoted(dir) + quiet), 2);
}

}  // namespace
