// marblebot-mapgen: the committed maps are exactly what the generator writes, and each map is
// usable: right size, closed border, every room reachable by the robot, start pose in the open.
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

namespace fs = std::filesystem;

namespace {

constexpr double kResolution = 0.05;  // m per pixel
constexpr unsigned char kFree = 254;
constexpr unsigned char kWall = 0;
constexpr double kRobotClearance = 0.35;  // m: robot radius 0.25 + 0.1 margin
constexpr double kStartClearance = 0.6;   // m
// Wider than half the widest door (2.0 m) and narrower than half a corridor (2.8 m): free
// space with this much clearance falls apart into rooms, the corridors counting as one.
constexpr double kRoomCoreClearance = 1.1;  // m
constexpr double kMinRoomCoreArea = 1.0;    // m^2, ignore slivers

struct MapCase {
  std::string name;  // relative to maps/, without extension
  double width_m;    // expected image size
  double height_m;
};

// gtest prints parameters in test names; show the map's name, not the object's bytes.
void PrintTo(const MapCase& map, std::ostream* os) {
  *os << map.name;
}

struct OfficeCase {
  std::string name;
  int min_rooms;  // rooms as counted by OfficeMapTest (see kRoomCoreClearance)
  int max_rooms;
};

void PrintTo(const OfficeCase& office, std::ostream* os) {
  *os << office.name;
}

const std::vector<MapCase>& mapCases() {
  static const std::vector<MapCase> cases{
      {"bigworld", 84, 56},
      {"smallworld", 20, 15},
      {"fixtures/empty_box", 10, 8},
      {"fixtures/corridor", 25.4, 5.4},  // 20 x 2.5 m corridor + 5 x 5 m room + walls
      {"fixtures/l_room", 12.4, 10.4},   // arms 12 x 4 and 4 x 10 m + walls
      {"fixtures/maze", 14, 14},
      {"fixtures/dead_end", 12.4, 10.4},  // 12 x 10 m room + walls
  };
  return cases;
}

fs::path committedMaps() {
  return fs::path(MARBLEBOT_SOURCE_DIR) / "maps";
}

std::string readText(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

cv::Mat readMap(const fs::path& png) {
  return cv::imread(png.string(), cv::IMREAD_UNCHANGED);
}

int runGenerator(const std::string& args) {
  const std::string command = std::string("\"") + MAPGEN_BINARY + "\" " + args + " 2>/dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A fresh, empty directory for one test's output.
fs::path scratchDir(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() /
                       ("marblebot_mapgen_test_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The numbers between '[' and ']' on the line starting with `key:`.
std::vector<double> yamlList(const std::string& yaml, const std::string& key) {
  std::istringstream lines(yaml);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(key + ":", 0) != 0) continue;
    const auto open = line.find('[');
    const auto close = line.find(']');
    if (open == std::string::npos || close == std::string::npos) return {};
    std::string inner = line.substr(open + 1, close - open - 1);
    for (char& c : inner) c = (c == ',') ? ' ' : c;
    std::istringstream numbers(inner);
    std::vector<double> values;
    for (double v; numbers >> v;) values.push_back(v);
    return values;
  }
  return {};
}

std::string yamlScalar(const std::string& yaml, const std::string& key) {
  std::istringstream lines(yaml);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  }
  return {};
}

// Distance in metres from every pixel to the nearest non-free pixel (0 on non-free pixels).
cv::Mat clearanceMetres(const cv::Mat& map) {
  const cv::Mat free_mask = (map == kFree);
  cv::Mat distance_px;
  cv::distanceTransform(free_mask, distance_px, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return distance_px * kResolution;
}

// Number of 4-connected components of a 0/255 mask, each at least min_pixels large.
int countComponents(const cv::Mat& mask, int min_pixels = 1) {
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4);
  int count = 0;
  for (int label = 1; label < n; ++label) {  // label 0 is the background
    if (stats.at<int>(label, cv::CC_STAT_AREA) >= min_pixels) ++count;
  }
  return count;
}

// Fraction of free pixels the robot can sweep: those within kRobotClearance (+1 px for the
// pixel grid) of a place where its inflated disc fits.
double sweptFraction(const cv::Mat& map, const cv::Mat& robot_fits) {
  const cv::Mat not_fits = (robot_fits == 0);
  cv::Mat distance_px;
  cv::distanceTransform(not_fits, distance_px, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Mat swept = (distance_px <= kRobotClearance / kResolution + 1.0) & (map == kFree);
  return static_cast<double>(cv::countNonZero(swept)) / cv::countNonZero(map == kFree);
}

bool borderClosed(const cv::Mat& map) {
  const int last_row = map.rows - 1;
  const int last_col = map.cols - 1;
  return cv::countNonZero(map.row(0)) == 0 && cv::countNonZero(map.row(last_row)) == 0 &&
         cv::countNonZero(map.col(0)) == 0 && cv::countNonZero(map.col(last_col)) == 0;
}

// "fixtures/maze" -> "fixtures_maze": test names allow no '/'.
template <typename Case>
std::string caseName(const testing::TestParamInfo<Case>& info) {
  std::string name = info.param.name;
  for (char& c : name) c = (c == '/') ? '_' : c;
  return name;
}

// Suites are named "mapgen" so that `ctest -R mapgen` selects them.

// --- (a) the committed files are the generator's output ----------------------------------

TEST(mapgen, RegeneratesCommittedMapsExactly) {
  const fs::path out = scratchDir("all");
  ASSERT_EQ(runGenerator("--out \"" + out.string() + "\""), 0);

  int png_count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (entry.path().extension() == ".png") ++png_count;
  }
  EXPECT_EQ(png_count, static_cast<int>(mapCases().size())) << "unexpected maps in " << out;

  for (const MapCase& map : mapCases()) {
    SCOPED_TRACE(map.name);
    const cv::Mat fresh = readMap(out / (map.name + ".png"));
    const cv::Mat committed = readMap(committedMaps() / (map.name + ".png"));
    ASSERT_FALSE(fresh.empty());
    ASSERT_FALSE(committed.empty());
    ASSERT_EQ(fresh.size(), committed.size());
    ASSERT_EQ(fresh.type(), committed.type());
    EXPECT_EQ(cv::countNonZero(fresh != committed), 0) << "pixels differ: rerun marblebot-mapgen";
    EXPECT_EQ(readText(out / (map.name + ".yaml")),
              readText(committedMaps() / (map.name + ".yaml")));
  }
  fs::remove_all(out);
}

TEST(mapgen, OnlyWritesTheNamedMap) {
  const fs::path out = scratchDir("only");
  ASSERT_EQ(runGenerator("--out \"" + out.string() + "\" --only maze"), 0);
  EXPECT_TRUE(fs::exists(out / "fixtures" / "maze.png"));
  EXPECT_TRUE(fs::exists(out / "fixtures" / "maze.yaml"));
  EXPECT_FALSE(fs::exists(out / "bigworld.png"));
  fs::remove_all(out);
}

TEST(mapgen, BadUsageExitsWithTwo) {
  EXPECT_EQ(runGenerator(""), 2);
  EXPECT_EQ(runGenerator("--out /tmp --only no_such_map"), 2);
  EXPECT_EQ(runGenerator("--bogus"), 2);
}

// --- (b) every committed map is usable ----------------------------------------------------

class CommittedMapTest : public testing::TestWithParam<MapCase> {
 protected:
  void SetUp() override {
    map_ = readMap(committedMaps() / (GetParam().name + ".png"));
    yaml_ = readText(committedMaps() / (GetParam().name + ".yaml"));
    ASSERT_FALSE(map_.empty()) << GetParam().name << ".png";
    ASSERT_FALSE(yaml_.empty()) << GetParam().name << ".yaml";
    clearance_ = clearanceMetres(map_);
  }
  cv::Mat map_;
  std::string yaml_;
  cv::Mat clearance_;
};

TEST_P(CommittedMapTest, IsAnEightBitMapOfFreeAndWallOnly) {
  ASSERT_EQ(map_.type(), CV_8UC1);
  const int free_or_wall = cv::countNonZero((map_ == kFree) | (map_ == kWall));
  EXPECT_EQ(free_or_wall, static_cast<int>(map_.total()));
}

TEST_P(CommittedMapTest, YamlFollowsMapServerConventions) {
  const std::string image = fs::path(GetParam().name).filename().string() + ".png";
  EXPECT_EQ(yamlScalar(yaml_, "image"), image);
  EXPECT_EQ(yamlScalar(yaml_, "resolution"), "0.05");
  EXPECT_EQ(yamlList(yaml_, "origin"), (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(yamlScalar(yaml_, "negate"), "0");
  EXPECT_EQ(yamlScalar(yaml_, "occupied_thresh"), "0.65");
  EXPECT_EQ(yamlScalar(yaml_, "free_thresh"), "0.196");
  EXPECT_EQ(yamlList(yaml_, "start").size(), 3u);
}

TEST_P(CommittedMapTest, HasTheSpecifiedSize) {
  EXPECT_NEAR(map_.cols * kResolution, GetParam().width_m, 1.0);
  EXPECT_NEAR(map_.rows * kResolution, GetParam().height_m, 1.0);
}

TEST_P(CommittedMapTest, BorderIsClosed) {
  EXPECT_TRUE(borderClosed(map_));
}

TEST_P(CommittedMapTest, FreeSpaceIsOneRegionWithNoSealedPockets) {
  EXPECT_EQ(countComponents(map_ == kFree), 1);
}

TEST_P(CommittedMapTest, EveryRoomIsReachableByTheRobot) {
  const cv::Mat robot_fits = (clearance_ >= kRobotClearance);
  EXPECT_EQ(countComponents(robot_fits), 1) << "the robot cannot get everywhere";
  EXPECT_GE(sweptFraction(map_, robot_fits), 0.98) << "free space the robot cannot reach";
}

TEST_P(CommittedMapTest, StartIsFreeWithClearance) {
  const std::vector<double> start = yamlList(yaml_, "start");
  ASSERT_EQ(start.size(), 3u);
  const int col = static_cast<int>(start[0] / kResolution);
  const int row = map_.rows - 1 - static_cast<int>(start[1] / kResolution);
  ASSERT_TRUE(col >= 0 && col < map_.cols && row >= 0 && row < map_.rows);
  EXPECT_EQ(map_.at<unsigned char>(row, col), kFree);
  EXPECT_GE(clearance_.at<float>(row, col), kStartClearance);
  EXPECT_GT(start[2], -3.14159266);
  EXPECT_LE(start[2], 3.14159266);
}

INSTANTIATE_TEST_SUITE_P(mapgen, CommittedMapTest, testing::ValuesIn(mapCases()),
                         caseName<MapCase>);

// Rooms of the office maps: free space with kRoomCoreClearance splits at every door, so each
// room leaves one core; the corridors, with the rooms they open into without a door (the
// entrance hall), leave one more. bigworld: 19 declared rooms -> 19 cores, smallworld: 5 -> 5.
class OfficeMapTest : public testing::TestWithParam<OfficeCase> {};

TEST_P(OfficeMapTest, HasTheSpecifiedRoomCount) {
  const cv::Mat map = readMap(committedMaps() / (GetParam().name + ".png"));
  ASSERT_FALSE(map.empty());
  const cv::Mat cores = (clearanceMetres(map) >= kRoomCoreClearance);
  const int min_pixels = static_cast<int>(kMinRoomCoreArea / (kResolution * kResolution));
  const int rooms = countComponents(cores, min_pixels);
  RecordProperty("room_cores", rooms);
  EXPECT_GE(rooms, GetParam().min_rooms);
  EXPECT_LE(rooms, GetParam().max_rooms);
}

INSTANTIATE_TEST_SUITE_P(mapgen, OfficeMapTest,
                         testing::Values(OfficeCase{"bigworld", 15, 20},
                                         OfficeCase{"smallworld", 4, 6}),
                         caseName<OfficeCase>);

}  // namespace
