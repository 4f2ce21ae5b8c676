// Scenario tests of `marblebot run`: they start the real binary (MARBLEBOT_BINARY) on small maps
// and check the user-facing contract of DESIGN.md: exit codes, the one stderr line on bad input,
// the files in --out, determinism, a second run into the same folder, Ctrl-C.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"

namespace {

namespace fs = std::filesystem;
using marblebot_test::Child;
using marblebot_test::describe;
using marblebot_test::ProcessResult;
using marblebot_test::readFile;
using marblebot_test::stagingFolderExists;
using marblebot_test::writeFile;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kSource = MARBLEBOT_SOURCE_DIR;
const std::string kSmallWorld = kSource + "/maps/smallworld.yaml";
const std::string kBigWorld = kSource + "/maps/bigworld.yaml";
const std::string kEmptyBox = kSource + "/maps/fixtures/empty_box.yaml";
const std::vector<std::string> kRunFiles = {"summary.json", "trajectory.csv",  "marbles.csv",
                                            "overview.png", "groundtruth.tum", "estimate.tum",
                                            "config.yaml"};

// ---------------------------------------------------------------- reading the outputs

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) items.push_back(item);
  if (!text.empty() && text.back() == sep) items.emplace_back();
  return items;
}

// Whitespace-separated fields.
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> items;
  std::istringstream in(line);
  for (std::string item; in >> item;) items.push_back(item);
  return items;
}

bool parseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

struct Point2D {
  double x = 0.0, y = 0.0;
};

struct Csv {
  std::string header;
  std::vector<std::vector<std::string>> rows;
};

Csv readCsv(const fs::path& path) {
  Csv csv;
  const auto lines = splitLines(readFile(path));
  if (lines.empty()) return csv;
  csv.header = lines.front();
  for (std::size_t i = 1; i < lines.size(); ++i) csv.rows.push_back(split(lines[i], ','));
  return csv;
}

/// The numeric trajectory rows (t,x,y,theta,est_x,...), failing the test on a bad field.
std::vector<std::vector<double>> trajectoryRows(const fs::path& path) {
  std::vector<std::vector<double>> rows;
  const Csv csv = readCsv(path);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    std::vector<double> row;
    for (const auto& item : csv.rows[i]) {
      double v = 0;
      EXPECT_TRUE(parseNumber(item, v)) << path << " row " << i + 1 << ": '" << item << "'";
      row.push_back(v);
    }
    EXPECT_EQ(row.size(), 12u) << path << " row " << i + 1;
    row.resize(12, 0.0);
    rows.push_back(row);
  }
  return rows;
}

double lastTrajectoryTime(const fs::path& path) {
  const auto rows = trajectoryRows(path);
  return rows.empty() ? -1.0 : rows.back()[0];
}

json readJson(const fs::path& path) {
  try {
    return json::parse(readFile(path));
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": does not parse as JSON: " << e.what();
    return json();
  }
}

json withoutWallClock(json j) {
  for (const char* key : {"wall_time_s", "real_time_factor", "profile"}) j.erase(key);
  return j;
}

// ---------------------------------------------------------------- fixture

class Scenario : public marblebot_test::ChildProcessTest {
 protected:
  Scenario() : ChildProcessTest("scenario") {}

  /// `marblebot run --map MAP --out OUT --quiet EXTRA...`; expects exit 0.
  ProcessResult runOk(const std::string& map, const fs::path& out,
                      const std::vector<std::string>& extra) {
    std::vector<std::string> args{"run", "--map", map, "--out", out.string(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    ProcessResult r = marblebot(args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return r;
  }
};

// ---------------------------------------------------------------- 1. determinism

TEST_F(Scenario, SameSeedGivesByteIdenticalOutputs) {
  const std::vector<std::string> args{"--seed", "42", "--duration", "30", "--marbles", "5"};
  runOk(kSmallWorld, tmp_ / "a", args);
  runOk(kSmallWorld, tmp_ / "b", args);
  for (const char* name :
       {"trajectory.csv", "marbles.csv", "groundtruth.tum", "estimate.tum", "config.yaml"}) {
    const std::string a = readFile(tmp_ / "a" / name), b = readFile(tmp_ / "b" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs between two runs with the same seed";
  }
  const json a = readJson(tmp_ / "a" / "summary.json");
  const json b = readJson(tmp_ / "b" / "summary.json");
  ASSERT_TRUE(a.is_object());
  EXPECT_EQ(withoutWallClock(a), withoutWallClock(b))
      << "diff: " << json::diff(withoutWallClock(a), withoutWallClock(b)).dump();
  // Not vacuous: the run moved and placed the marbles it was asked for.
  EXPECT_GT(a.value("distance_m", 0.0), 0.5);
  EXPECT_EQ(readCsv(tmp_ / "a" / "marbles.csv").rows.size(), 5u);
}

// Issue #14: no wall clock decides anything. The same seed run alone and then beside processes
// that burn every core (so that the run gets a fraction of the CPU and any time limit would cut
// its searches short) gives every output file byte for byte, summary.json with its wall-clock
// fields (wall_time_s, real_time_factor, profile) left out. A scan-like map from the generator
// with its narrow doors and ragged walls, so that planning, relocalization and the clearance
// checks are all exercised.
TEST_F(Scenario, SameSeedBesideACpuBurnerGivesByteIdenticalOutputs) {
  const fs::path plans = tmp_ / "plans";
  fs::create_directories(plans);
  {
    std::vector<std::string> args{MARBLEBOT_MAPGEN, "office", "--seed", "3",           "--size",
                                  "30x20",          "--scan", "--out",  plans.string()};
    std::string command;
    for (const auto& a : args) command += "'" + a + "' ";
    ASSERT_EQ(std::system((command + ">/dev/null 2>&1").c_str()), 0) << command;
  }
  const std::string map = (plans / "office_3_scan.yaml").string();
  const std::vector<std::string> args{"--seed", "5", "--duration", "120", "--marbles", "6"};
  runOk(map, tmp_ / "alone", args);
  std::vector<pid_t> burners;
  const unsigned cores = std::max(2u, std::thread::hardware_concurrency());
  for (unsigned i = 0; i < 2 * cores; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      volatile std::uint64_t x = 0;
      for (;;) x = x * 6364136223846793005ULL + 1;  // until killed
    }
    burners.push_back(pid);
  }
  runOk(map, tmp_ / "loaded", args);
  for (pid_t pid : burners) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(tmp_ / "alone")) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    ASSERT_TRUE(fs::exists(tmp_ / "loaded" / name)) << name;
    ++compared;
    if (name == "summary.json") {
      const json a = withoutWallClock(readJson(entry.path()));
      const json b = withoutWallClock(readJson(tmp_ / "loaded" / name));
      EXPECT_EQ(a, b) << "diff: " << json::diff(a, b).dump();
      EXPECT_GT(a.value("distance_m", 0.0), 5.0);  // not vacuous: the robot drove legs
    } else {
      EXPECT_TRUE(readFile(entry.path()) == readFile(tmp_ / "loaded" / name))
          << name << " differs between the run alone and the run beside a CPU burner";
    }
  }
  EXPECT_GE(compared, static_cast<int>(kRunFiles.size()));
}

TEST_F(Scenario, DifferentSeedGivesDifferentMarbleLayout) {
  runOk(kSmallWorld, tmp_ / "a", {"--seed", "42", "--duration", "5", "--marbles", "5"});
  runOk(kSmallWorld, tmp_ / "b", {"--seed", "43", "--duration", "5", "--marbles", "5"});
  auto positions = [](const fs::path& path) {
    const Csv csv = readCsv(path);
    EXPECT_EQ(csv.header.rfind("id,x,y,", 0), 0u) << csv.header;
    std::vector<std::pair<std::string, std::string>> xy;
    for (const auto& row : csv.rows)
      if (row.size() >= 3) xy.emplace_back(row[1], row[2]);
    return xy;
  };
  const auto a = positions(tmp_ / "a" / "marbles.csv");
  const auto b = positions(tmp_ / "b" / "marbles.csv");
  EXPECT_EQ(a.size(), 5u);
  EXPECT_EQ(b.size(), 5u);
  EXPECT_NE(a, b) << "seeds 42 and 43 placed the marbles identically";
}

// ---------------------------------------------------------------- 2. outputs

TEST_F(Scenario, SummaryHasTheContractKeys) {
  runOk(kSmallWorld, tmp_ / "out", {"--seed", "7", "--duration", "30", "--marbles", "5"});
  const json s = readJson(tmp_ / "out" / "summary.json");
  ASSERT_TRUE(s.is_object());
  auto number = [&](const json& j, const std::string& key) {
    EXPECT_TRUE(j.contains(key) && j[key].is_number()) << key << " in " << j.dump();
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
  };
  auto integer = [&](const json& j, const std::string& key) {
    EXPECT_TRUE(j.contains(key) && j[key].is_number_integer()) << key << " in " << j.dump();
    return j.contains(key) && j[key].is_number_integer() ? j[key].get<long long>() : -1LL;
  };
  auto object = [&](const std::string& key) {
    EXPECT_TRUE(s.contains(key) && s[key].is_object()) << key;
    return s.contains(key) && s[key].is_object() ? s[key] : json::object();
  };
  EXPECT_EQ(s.value("version", ""), "0.1.0");
  EXPECT_EQ(integer(s, "seed"), 7);
  EXPECT_NE(s.value("map", "").find("smallworld"), std::string::npos) << s["map"];
  EXPECT_DOUBLE_EQ(number(s, "sim_time_s"), 30.0);
  EXPECT_GE(number(s, "wall_time_s"), 0.0);
  EXPECT_GT(number(s, "real_time_factor"), 0.0);
  EXPECT_EQ(integer(s, "ticks"), 3000);  // 30 s at the default dt 0.01 s
  // Each collision is listed with where it began.
  ASSERT_TRUE(s.contains("collision_log") && s["collision_log"].is_array());
  EXPECT_EQ(integer(s, "collisions"), static_cast<long long>(s["collision_log"].size()));
  EXPECT_GT(number(s, "distance_m"), 0.5);
  EXPECT_TRUE(s.contains("completed") && s["completed"].is_boolean() && s["completed"].get<bool>());
  EXPECT_TRUE(s.contains("exit_reason") && s["exit_reason"].is_string() &&
              !s["exit_reason"].get<std::string>().empty());
  EXPECT_NE(s.value("exit_reason", ""), "interrupted");

  const json modules = object("modules");
  EXPECT_FALSE(modules.empty());
  // The defaults of `run`: every module on (issue #8).
  const std::map<std::string, std::string> defaults{
      {"localization", "pf"}, {"route", "tsp"},  {"planner", "ompl"},     {"avoidance", "fuzzy"},
      {"vision", "on"},       {"collect", "on"}, {"behaviour", "mission"}};
  for (const auto& [module, mode] : defaults) EXPECT_EQ(modules.value(module, ""), mode) << module;
  const json rooms = object("rooms");
  EXPECT_GE(integer(rooms, "total"), 3);  // smallworld has 5 rooms and a corridor
  EXPECT_LE(integer(rooms, "visited"), integer(rooms, "total"));
  const json marbles = object("marbles");
  EXPECT_EQ(integer(marbles, "total"), 5);
  // marbles.csv lists each marble with ground truth: the summary's counts must agree with it.
  const Csv marble_rows = readCsv(tmp_ / "out" / "marbles.csv");
  long long collected_rows = 0, mapped_rows = 0, within_rows = 0;
  for (const auto& row : marble_rows.rows) {
    ASSERT_EQ(row.size(), 9u);
    collected_rows += row[3] == "1";
    mapped_rows += row[5] == "1";
    within_rows += row[5] == "1" && std::stod(row[8]) <= 0.3;
  }
  EXPECT_EQ(integer(marbles, "collected"), collected_rows);
  EXPECT_EQ(integer(marbles, "mapped"), mapped_rows);
  EXPECT_EQ(integer(marbles, "mapped_within_0_3m"), within_rows);
  ASSERT_TRUE(marbles.contains("position_error_m"));
  EXPECT_TRUE(marbles["position_error_m"].is_null() || marbles["position_error_m"].is_number());
  const json loc = object("localization");
  EXPECT_EQ(loc.value("mode", ""), "pf");
  const double rmse = number(loc, "rmse_m"), max_error = number(loc, "max_error_m");
  EXPECT_GE(rmse, 0.0);
  EXPECT_GE(max_error, rmse);
  EXPECT_GE(number(loc, "heading_rmse_deg"), 0.0);
  const json mission = object("mission");
  // 30 s of mission: the first leg is planned, and the camera takes a frame a second at least.
  EXPECT_GE(number(mission, "plans"), 1.0);
  EXPECT_GE(number(mission, "camera_frames"), 30.0);
  EXPECT_LE(number(mission, "nodes_skipped"), number(rooms, "total"));
  EXPECT_LE(number(mission, "marbles_fetched"), 5.0);
  EXPECT_TRUE(mission.contains("events") && mission["events"].is_array());
  EXPECT_TRUE(mission.contains("route") && mission["route"].is_string());
  const json profile = object("profile");
  EXPECT_FALSE(profile.empty());
  for (const char* phase : {"sim_lidar", "localization", "camera_render", "vision", "planning"})
    EXPECT_TRUE(profile.contains(phase)) << phase;
  for (const auto& [phase, seconds] : profile.items())
    EXPECT_TRUE(seconds.is_number() && seconds.get<double>() >= 0.0) << phase;
}

TEST_F(Scenario, TrajectoryHasTheHeaderAndTheConfiguredRate) {
  const std::string header = "t,x,y,theta,est_x,est_y,est_theta,odom_x,odom_y,odom_theta,v,omega";
  for (const double rate_hz : {10.0, 4.0}) {
    SCOPED_TRACE("trajectory_rate_hz " + std::to_string(rate_hz));
    const fs::path out = tmp_ / ("rate" + std::to_string(static_cast<int>(rate_hz)));
    std::vector<std::string> extra{"--duration", "30", "--marbles", "3"};
    if (rate_hz != 10.0) extra.insert(extra.end(), {"--set", "output.trajectory_rate_hz=4"});
    runOk(kSmallWorld, out, extra);
    EXPECT_EQ(readCsv(out / "trajectory.csv").header, header);
    const auto rows = trajectoryRows(out / "trajectory.csv");
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(30 * rate_hz + 1));
    for (std::size_t i = 0; i < rows.size(); ++i)
      ASSERT_NEAR(rows[i][0], static_cast<double>(i) / rate_hz, 1e-3) << "row " << i + 1;
    // The first row is the start pose of smallworld.yaml (start: [2.5, 7.5, 0.0]).
    EXPECT_NEAR(rows.front()[1], 2.5, 1e-9);
    EXPECT_NEAR(rows.front()[2], 7.5, 1e-9);
    EXPECT_NEAR(rows.front()[3], 0.0, 1e-9);
  }
}

TEST_F(Scenario, TumFilesAreWellFormedAndMatchTheTrajectory) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out, {"--duration", "20", "--marbles", "3"});
  const auto rows = trajectoryRows(out / "trajectory.csv");
  ASSERT_FALSE(rows.empty());
  for (const auto& [name, x_column] :
       std::vector<std::pair<std::string, int>>{{"groundtruth.tum", 1}, {"estimate.tum", 4}}) {
    SCOPED_TRACE(name);
    std::vector<std::vector<double>> poses;
    for (const auto& line : splitLines(readFile(out / name))) {
      if (line.empty() || line[0] == '#') continue;
      const auto items = fields(line);
      ASSERT_EQ(items.size(), 8u) << line;
      std::vector<double> v(8);
      for (int i = 0; i < 8; ++i) ASSERT_TRUE(parseNumber(items[i], v[i])) << line;
      const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
      ASSERT_NEAR(norm, 1.0, 1e-5) << line;
      poses.push_back(v);
    }
    ASSERT_EQ(poses.size(), rows.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (i > 0) {
        ASSERT_GT(poses[i][0], poses[i - 1][0]) << "timestamps must increase";
      }
      ASSERT_NEAR(poses[i][0], rows[i][0], 1e-3);
      ASSERT_NEAR(poses[i][1], rows[i][x_column], 1e-4);
      ASSERT_NEAR(poses[i][2], rows[i][x_column + 1], 1e-4);
      // A rotation about z only, by theta.
      const double theta = rows[i][x_column + 2];
      ASSERT_NEAR(std::abs(poses[i][6]), std::abs(std::sin(theta / 2)), 1e-4);
      ASSERT_NEAR(std::abs(poses[i][7]), std::abs(std::cos(theta / 2)), 1e-4);
    }
  }
}

TEST_F(Scenario, OverviewPngDecodes) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out, {"--duration", "10", "--marbles", "5"});
  ASSERT_TRUE(fs::exists(out / "overview.png"));
  EXPECT_GT(fs::file_size(out / "overview.png"), 5000u);
  const cv::Mat image = cv::imread((out / "overview.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "overview.png does not decode";
  EXPECT_GE(std::min(image.cols, image.rows), 100);
  // Not one flat colour: map, path and marbles are drawn.
  cv::Mat gray;
  image.reshape(1).copyTo(gray);
  double lo = 0, hi = 0;
  cv::minMaxLoc(gray, &lo, &hi);
  EXPECT_GT(hi - lo, 100.0);
  // No temporary files are left behind.
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST_F(Scenario, SimTimeEqualsDuration) {
  const fs::path out = tmp_ / "out";
  // The wander: it never ends by itself (a mission here can complete sooner since issue #18).
  runOk(kEmptyBox, out, {"--duration", "12.5", "--marbles", "2", "--route", "none"});
  const json s = readJson(out / "summary.json");
  EXPECT_DOUBLE_EQ(s.value("sim_time_s", -1.0), 12.5);
  EXPECT_DOUBLE_EQ(s.value("time_limit_s", -1.0), 12.5) << "an explicit --duration is kept";
  EXPECT_EQ(s.value("ticks", -1), 1250);
  EXPECT_NEAR(lastTrajectoryTime(out / "trajectory.csv"), 12.5, 1e-9);
}

// sim.duration_s 0 (the default): a mission's limit is mission.time_limit_factor x its route's
// nominal time, route length / (0.5 x control.max_speed_m_s) + nodes x look_turn / look rate,
// and at least 3600 s. The route's nodes and geodesic length are read from summary.json.
// The oracle (issue #18): the shortest open tour from the start that touches every marble (the
// robot's centre within robot radius + marble radius of it). In the empty box every place at
// the clearance is joined by a straight line, so an independent computation is exact enough:
// every visiting order, and along each order the best touching places on a 2 cm lattice of each
// marble's touching disc (dynamic programming), with straight legs. The oracle's geodesics run
// on a 0.2 m grid (measured: 10.00 m against 9.53 m here, 5% longer on these short legs) and its
// places are refined by a heuristic: within 6% of this, and not below it by more than the
// lattice's error.
TEST_F(Scenario, OracleTourTouchesEveryMarbleAlmostAsShortAsAnExactStraightLineTour) {
  const fs::path out = tmp_ / "oracle";
  runOk(kEmptyBox, out, {"--marbles", "3"});
  const json s = readJson(out / "summary.json");
  ASSERT_TRUE(s.contains("efficiency")) << s.dump();
  const double oracle = s["efficiency"].value("oracle_tour_m", -1.0);
  std::vector<Point2D> marbles;
  for (const auto& row : readCsv(out / "marbles.csv").rows)
    marbles.push_back({std::stod(row[1]), std::stod(row[2])});
  ASSERT_EQ(marbles.size(), 3u);
  const Point2D start{s["start"][0].get<double>(), s["start"][1].get<double>()};
  const double touch = 0.25 + 0.5, clearance = 0.30;  // robot and marble radii; radius + margin
  // empty_box: free [0.2, 9.8] x [0.2, 7.8] m (10 x 8 m, 0.2 m walls); places keep the clearance.
  const auto fits = [&](Point2D p) {
    return p.x >= 0.2 + clearance && p.x <= 9.8 - clearance && p.y >= 0.2 + clearance &&
           p.y <= 7.8 - clearance;
  };
  std::vector<std::vector<Point2D>> discs(3);
  for (int k = 0; k < 3; ++k)
    for (double dx = -touch; dx <= touch; dx += 0.02)
      for (double dy = -touch; dy <= touch; dy += 0.02) {
        const Point2D p{marbles[k].x + dx, marbles[k].y + dy};
        if (std::hypot(dx, dy) <= touch && fits(p)) discs[k].push_back(p);
      }
  std::vector<int> order{0, 1, 2};
  double best = INFINITY;
  do {
    std::vector<double> cost;  // best tour length ending at each place of the current marble
    std::vector<Point2D> places{start};
    std::vector<double> previous{0.0};
    for (int k : order) {
      cost.assign(discs[k].size(), INFINITY);
      for (std::size_t j = 0; j < discs[k].size(); ++j)
        for (std::size_t i = 0; i < places.size(); ++i)
          cost[j] = std::min(cost[j], previous[i] + std::hypot(discs[k][j].x - places[i].x,
                                                               discs[k][j].y - places[i].y));
      places = discs[k];
      previous = cost;
    }
    best = std::min(best, *std::min_element(previous.begin(), previous.end()));
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_LT(oracle, 1.06 * best) << "exact straight-line tour " << best << " m";
  EXPECT_GT(oracle, best - 0.05) << "exact straight-line tour " << best << " m";
  EXPECT_NEAR(s["efficiency"].value("distance_over_oracle", -1.0),
              s.value("distance_m", 0.0) / oracle, 1e-9);
}

TEST_F(Scenario, DefaultTimeLimitIsTheMissionsOwnFromItsRoute) {
  const auto route_of = [](const json& s, int& nodes, double& length_m) {
    const std::string route =
        s.at("mission").at("route").get<std::string>();  // "tsp: 4 nodes, 12.3 m ..."
    std::istringstream in(route.substr(route.find(':') + 1));
    std::string word;
    in >> nodes >> word >> length_m;
  };
  const fs::path floor_out = tmp_ / "floor";
  runOk(kEmptyBox, floor_out, {"--marbles", "1"});
  const json floor = readJson(floor_out / "summary.json");
  EXPECT_EQ(floor.value("exit_reason", ""), "mission_complete");
  EXPECT_DOUBLE_EQ(floor.value("time_limit_s", -1.0), 3600.0) << "a small route: the 3600 s floor";

  const fs::path out = tmp_ / "factor";
  runOk(kEmptyBox, out,
        {"--marbles", "1", "--set", "mission.time_limit_factor=90", "--set",
         "mission.look_turn_rate_rad_s=0.1"});
  const json s = readJson(out / "summary.json");
  int nodes = 0;
  double length_m = 0.0;
  route_of(s, nodes, length_m);
  ASSERT_GT(nodes, 0) << s.at("mission").dump();
  const double look_s = 320.0 * M_PI / 180.0 / 0.1;  // look_turn_deg (default) / look rate
  const double expected = 90.0 * (length_m / 0.5 + nodes * look_s);
  ASSERT_GT(expected, 3600.0) << "the factor must lift the limit above the floor";
  // The summary prints the route length to 4 significant digits.
  EXPECT_NEAR(s.value("time_limit_s", -1.0), expected, 90.0 * length_m / 0.5 * 1e-3 + 1e-6);
}

TEST_F(Scenario, TruthLocalizationHasZeroError) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out, {"--duration", "30", "--marbles", "3", "--localization", "truth"});
  const json loc = readJson(out / "summary.json").value("localization", json::object());
  EXPECT_EQ(loc.value("mode", ""), "truth");
  EXPECT_EQ(loc.value("rmse_m", -1.0), 0.0);
  EXPECT_EQ(loc.value("max_error_m", -1.0), 0.0);
  EXPECT_EQ(loc.value("heading_rmse_deg", -1.0), 0.0);
  for (const auto& row : trajectoryRows(out / "trajectory.csv")) {
    ASSERT_EQ(row[4], row[1]);
    ASSERT_EQ(row[5], row[2]);
    ASSERT_EQ(row[6], row[3]);
  }
}

// The particle filter feeds the estimate: it stays near the truth while odometry drifts, and
// --carmen-log writes one ROBOTLASER1 line per scan with odometry (never truth) poses.
TEST_F(Scenario, ParticleFilterTracksAndWritesACarmenLog) {
  const fs::path out = tmp_ / "out";
  const fs::path log = tmp_ / "run.carmen";
  runOk(
      kSmallWorld, out,
      {"--duration", "60", "--marbles", "3", "--localization", "pf", "--carmen-log", log.string()});
  const json loc = readJson(out / "summary.json").value("localization", json::object());
  EXPECT_EQ(loc.value("mode", ""), "pf");
  EXPECT_LT(loc.value("rmse_m", 1e9), 0.10);
  EXPECT_GT(loc.value("odometry_final_error_m", 0.0), loc.value("rmse_m", 1e9));
  EXPECT_GT(loc.value("filter", json::object()).value("updates", 0.0), 10.0);
  std::ifstream in(log);
  ASSERT_TRUE(in) << log;
  int lines = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("ROBOTLASER1 ", 0) == 0) ++lines;
  EXPECT_EQ(lines, 601);  // 10 Hz for 60 s, plus the scan at t = 0.01 s
  EXPECT_FALSE(fs::exists(log.string() + ".partial"));
}

TEST_F(Scenario, OdometryLocalizationDrifts) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out, {"--duration", "30", "--marbles", "3", "--localization", "odom"});
  const json loc = readJson(out / "summary.json").value("localization", json::object());
  EXPECT_EQ(loc.value("mode", ""), "odom");
  EXPECT_GT(loc.value("rmse_m", 0.0), 1e-3);
  EXPECT_GT(loc.value("max_error_m", 0.0), loc.value("rmse_m", 0.0));
  // In odom mode the estimate is the odometry, and it leaves the truth.
  const auto rows = trajectoryRows(out / "trajectory.csv");
  ASSERT_FALSE(rows.empty());
  for (const auto& row : rows) {
    ASSERT_EQ(row[4], row[7]);
    ASSERT_EQ(row[5], row[8]);
  }
  EXPECT_GT(std::hypot(rows.back()[1] - rows.back()[4], rows.back()[2] - rows.back()[5]), 1e-3);
}

// ---------------------------------------------------------------- 3. bad input

// Fixture files for the bad-input cases, made fresh in the test's temporary folder.
struct BadInputFiles {
  explicit BadInputFiles(const fs::path& dir) : dir(dir) {
    writeFile(dir / "map.png", "this is a text file, not an image\n");
    writeFile(dir / "empty.png", "");
    const std::string png = readFile(kSource + "/maps/fixtures/empty_box.png");
    writeFile(dir / "truncated.png", png.substr(0, png.size() / 2));
    cv::imwrite((dir / "black.png").string(), cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)));
    cv::Mat narrow(100, 100, CV_8UC1, cv::Scalar(0));
    narrow.colRange(48, 52).setTo(255);  // 4 px = 0.2 m free: the 0.25 m robot does not fit
    cv::imwrite((dir / "narrow.png").string(), narrow);
    const std::string image = "image: " + kSource + "/maps/fixtures/empty_box.png\n";
    writeFile(dir / "wrong_type.yaml", image + "resolution: abc\norigin: [0.0, 0.0, 0.0]\n");
    writeFile(dir / "unknown_key.yaml",
              image + "resolution: 0.05\norigin: [0.0, 0.0, 0.0]\ncolour: blue\n");
    writeFile(dir / "negative_resolution.yaml",
              image + "resolution: -0.05\norigin: [0.0, 0.0, 0.0]\n");
    writeFile(dir / "config_unknown.yaml", "lidar:\n  beams: 100\n  laser_colour: red\n");
    writeFile(dir / "config_beams.yaml", "lidar:\n  beams: 0\n");
    writeFile(dir / "config_dt0.yaml", "sim:\n  dt_s: 0\n");
    writeFile(dir / "config_dtneg.yaml", "sim:\n  dt_s: -0.01\n");
    writeFile(dir / "a_file", "not a folder\n");
  }
  std::string operator()(const std::string& name) const { return (dir / name).string(); }
  fs::path dir;
};

struct BadInputCase {
  std::string name;
  /// The arguments, given the fixture files and the (not yet existing) --out folder.
  std::function<std::vector<std::string>(const BadInputFiles&, const std::string& out)> args;
  std::vector<std::string> stderr_names;  ///< what the one stderr line must mention
};

std::vector<std::string> runArgs(const std::string& map, const std::string& out,
                                 std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run", "--map", map, "--out", out};
  if (std::find(extra.begin(), extra.end(), "--duration") == extra.end())
    args.insert(args.end(), {"--duration", "5"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// Test names and gtest's parameter printout show the case name, not the bytes of the struct.
void PrintTo(const BadInputCase& c, std::ostream* os) {
  *os << c.name;
}

using Files = const BadInputFiles&;
using Out = const std::string&;

const std::vector<BadInputCase> kBadInputCases = {
    {"MissingMapFile",
     [](Files f, Out o) { return runArgs(f("no_such_map.yaml"), o); },
     {"no_such_map.yaml"}},
    {"TextFileNamedPng", [](Files f, Out o) { return runArgs(f("map.png"), o); }, {"map.png"}},
    {"EmptyPng", [](Files f, Out o) { return runArgs(f("empty.png"), o); }, {"empty.png"}},
    {"TruncatedPng",
     [](Files f, Out o) { return runArgs(f("truncated.png"), o); },
     {"truncated.png"}},
    {"AllBlackMap", [](Files f, Out o) { return runArgs(f("black.png"), o); }, {"black.png"}},
    {"FreeSpaceTooNarrowForTheRobot",
     [](Files f, Out o) { return runArgs(f("narrow.png"), o); },
     {"narrow.png"}},
    {"MapYamlWrongType",
     [](Files f, Out o) { return runArgs(f("wrong_type.yaml"), o); },
     {"wrong_type.yaml", "resolution", "abc"}},
    {"MapYamlUnknownKey",
     [](Files f, Out o) { return runArgs(f("unknown_key.yaml"), o); },
     {"unknown_key.yaml", "colour"}},
    {"MapYamlNegativeResolution",
     [](Files f, Out o) { return runArgs(f("negative_resolution.yaml"), o); },
     {"negative_resolution.yaml", "resolution", "-0.05"}},
    {"ConfigUnknownKey",
     [](Files f, Out o) {
       return runArgs(kEmptyBox, o, {"--config", f("config_unknown.yaml")});
     },
     {"config_unknown.yaml", "laser_colour"}},
    {"ConfigZeroBeams",
     [](Files f, Out o) {
       return runArgs(kEmptyBox, o, {"--config", f("config_beams.yaml")});
     },
     {"config_beams.yaml", "lidar.beams"}},
    {"ConfigZeroDt",
     [](Files f, Out o) {
       return runArgs(kEmptyBox, o, {"--config", f("config_dt0.yaml")});
     },
     {"config_dt0.yaml", "dt_s"}},
    {"ConfigNegativeDt",
     [](Files f, Out o) {
       return runArgs(kEmptyBox, o, {"--config", f("config_dtneg.yaml")});
     },
     {"config_dtneg.yaml", "dt_s", "-0.01"}},
    {"MissingConfigFile",
     [](Files f, Out o) {
       return runArgs(kEmptyBox, o, {"--config", f("no_such_config.yaml")});
     },
     {"no_such_config.yaml"}},
    {"SetWrongType",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--set", "lidar.beams=zero"});
     },
     {"lidar.beams", "zero"}},
    {"SetZeroBeams",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--set", "lidar.beams=0"});
     },
     {"lidar.beams"}},
    {"SetUnknownKey",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--set", "lidar.colour=red"});
     },
     {"lidar.colour"}},
    {"NegativeDuration",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--duration", "-3"});
     },
     {"duration"}},
    {"TooManyMarbles",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--marbles", "10000"});
     },
     {"marbles"}},
    {"StartInsideAWall",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--start", "0.02,0.02"});
     },
     {"--start", "0.02"}},
    {"StartOutsideTheMap",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--start", "-50,3"});
     },
     {"--start", "-50"}},
    {"StartNotANumber",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--start", "1,y"});
     },
     {"--start", "y"}},
    {"NegativeSeed",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--seed", "-1"});
     },
     {"--seed", "-1"}},
    {"SeedAboveUint64",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--seed", "18446744073709551616"});
     },
     {"--seed", "18446744073709551616"}},
    {"EmptyOut", [](Files, Out) { return runArgs(kEmptyBox, ""); }, {"--out"}},
    {"UnknownFlag",
     [](Files, Out o) { return runArgs(kEmptyBox, o, {"--frobnicate"}); },
     {"--frobnicate"}},
    {"UnknownSubcommand",
     [](Files, Out o) {
       return std::vector<std::string>{"frobnicate", "--map", kEmptyBox, "--out", o};
     },
     {"frobnicate"}},
    {"RouteBogus",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--route", "bogus"});
     },
     {"--route", "bogus"}},
    {"LocalizationBogus",
     [](Files, Out o) {
       return runArgs(kEmptyBox, o, {"--localization", "bogus"});
     },
     {"--localization", "bogus"}},
    {"OutIsAFile", [](Files f, Out) { return runArgs(kEmptyBox, f("a_file")); }, {"a_file"}},
};

class BadInput : public Scenario, public ::testing::WithParamInterface<BadInputCase> {};

TEST_P(BadInput, ExitsTwoWithOneLineNamingTheCulpritAndWritesNoSummary) {
  const BadInputCase& c = GetParam();
  const BadInputFiles files(tmp_);
  const fs::path out = tmp_ / "fresh" / "out";
  const ProcessResult r = marblebot(c.args(files, out.string()));
  SCOPED_TRACE(describe(r));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.signal, 0);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "expected exactly one line";
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(r.err.rfind("marblebot: ", 0), 0u);
  for (const std::string& name : c.stderr_names)
    EXPECT_NE(r.err.find(name), std::string::npos) << "stderr does not name '" << name << "'";
  for (const char* noise : {"Aborted", "terminate called", "Sanitizer", "runtime error",
                            "Segmentation", "internal error", "core dumped"})
    EXPECT_EQ(r.err.find(noise), std::string::npos) << noise;
  EXPECT_TRUE(r.out.empty()) << "nothing on stdout on bad input";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(tmp_ / "fresh" / "summary.json"));
  EXPECT_FALSE(fs::exists(tmp_ / "summary.json"));
  EXPECT_FALSE(fs::exists(tmp_ / "out")) << "a default out/ folder was created";
}

INSTANTIATE_TEST_SUITE_P(Run, BadInput, ::testing::ValuesIn(kBadInputCases),
                         [](const auto& info) { return info.param.name; });

// --duration and --seed reach the config unchanged (not rounded, not wrapped).
TEST_F(Scenario, DurationAndSeedAreTakenExactly) {
  const ProcessResult r = marblebot({"run", "--map", kEmptyBox, "--print-config", "--duration",
                                     "12.3456789", "--seed", "18446744073709551615"});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("duration_s: 12.3456789"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seed: 18446744073709551615"), std::string::npos) << r.out;

  const fs::path out = tmp_ / "out";
  runOk(kEmptyBox, out, {"--duration", "1", "--marbles", "2", "--seed", "18446744073709551615"});
  const json s = readJson(out / "summary.json");
  ASSERT_TRUE(s.contains("seed") && s["seed"].is_number_unsigned()) << s.dump();
  EXPECT_EQ(s["seed"].get<std::uint64_t>(), 18446744073709551615ULL);
}

// ---------------------------------------------------------------- 4. a second run, same --out

// Every run file in `out` is either absent or byte-identical to `before`, and a summary.json
// present belongs to the trajectory next to it.
void expectFirstRunIntactOrAbsent(const fs::path& out,
                                  const std::map<std::string, std::string>& before) {
  for (const auto& name : kRunFiles) {
    if (fs::exists(out / name)) {
      EXPECT_TRUE(readFile(out / name) == before.at(name)) << name << " was changed";
    }
  }
  if (fs::exists(out / "summary.json")) {
    ASSERT_TRUE(fs::exists(out / "trajectory.csv")) << "summary.json without its trajectory";
    const json s = readJson(out / "summary.json");
    EXPECT_EQ(s.value("seed", -1), 5);
    EXPECT_NEAR(s.value("sim_time_s", -1.0), lastTrajectoryTime(out / "trajectory.csv"), 1e-6);
  }
}

TEST_F(Scenario, SecondRunIntoTheSameFolder) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out, {"--seed", "5", "--duration", "10", "--marbles", "4"});
  std::map<std::string, std::string> before;
  for (const auto& name : kRunFiles) {
    ASSERT_TRUE(fs::exists(out / name)) << name;
    before[name] = readFile(out / name);
  }
  // Bad input found before the run starts, and bad input found while building the world.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--set", "lidar.beams=0"}, {"--marbles", "100000"}}) {
    SCOPED_TRACE(bad[0] + " " + bad[1]);
    std::vector<std::string> args{"run",    "--map", kSmallWorld,  "--out", out.string(),
                                  "--seed", "9",     "--duration", "20",    "--quiet"};
    args.insert(args.end(), bad.begin(), bad.end());
    const ProcessResult r = marblebot(args);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    expectFirstRunIntactOrAbsent(out, before);
  }
  // A good second run replaces every file.
  const std::vector<std::string> second{"--seed", "9", "--duration", "20", "--marbles", "4"};
  runOk(kSmallWorld, out, second);
  const json s = readJson(out / "summary.json");
  EXPECT_EQ(s.value("seed", -1), 9);
  EXPECT_DOUBLE_EQ(s.value("sim_time_s", -1.0), 20.0);
  EXPECT_NEAR(lastTrajectoryTime(out / "trajectory.csv"), 20.0, 1e-9);
  // ... with exactly what a run into a fresh folder writes.
  runOk(kSmallWorld, tmp_ / "fresh", second);
  for (const char* name :
       {"trajectory.csv", "marbles.csv", "groundtruth.tum", "estimate.tum", "config.yaml"})
    EXPECT_TRUE(readFile(out / name) == readFile(tmp_ / "fresh" / name)) << name;
  EXPECT_EQ(withoutWallClock(s), withoutWallClock(readJson(tmp_ / "fresh" / "summary.json")));
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

// ---------------------------------------------------------------- 4b. the mission (issue #8)

// The whole mission on smallworld: every room visited, every marble seen, mapped near where
// the simulator put it (marbles.csv: ground truth beside the robot's map), and collected,
// without a collision, the particle filter tracking the truth.
TEST_F(Scenario, MissionMapsAndCollectsEveryMarbleOnSmallworld) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out, {"--seed", "3", "--duration", "600", "--marbles", "5"});
  const json s = readJson(out / "summary.json");
  EXPECT_EQ(s.value("exit_reason", ""), "mission_complete");
  EXPECT_LT(s.value("sim_time_s", 1e9), 600.0);
  EXPECT_EQ(s.value("collisions", -1), 0);
  const json rooms = s.value("rooms", json::object());
  EXPECT_GT(rooms.value("total", 0), 1);
  // Every node visited, or passed over with its view seen from elsewhere (issue #18; the key
  // is there when a node was).
  EXPECT_EQ(rooms.value("visited", -1) + rooms.value("passed", 0), rooms.value("total", 0));
  EXPECT_GT(rooms.value("visited", -1), 0);
  const Csv marbles = readCsv(out / "marbles.csv");
  ASSERT_EQ(marbles.rows.size(), 5u);
  for (const auto& row : marbles.rows) {
    ASSERT_GE(row.size(), 9u);
    EXPECT_EQ(row[3], "1") << "marble " << row[0] << " not collected";
    ASSERT_EQ(row[5], "1") << "marble " << row[0] << " not mapped";
    const double error =
        std::hypot(std::stod(row[6]) - std::stod(row[1]), std::stod(row[7]) - std::stod(row[2]));
    EXPECT_LT(error, 0.3) << "marble " << row[0];
  }
  const json loc = s.value("localization", json::object());
  EXPECT_LT(loc.value("rmse_m", 1e9), 0.08);
  EXPECT_LT(loc.value("max_error_m", 1e9), 0.3);
  EXPECT_GT(loc.value("odometry_final_error_m", 0.0), loc.value("rmse_m", 1e9));
}

// Module toggles: each run completes and the summary shows the module off or swapped.
struct ToggleCase {
  std::string name;
  std::vector<std::string> flags;
  std::function<void(const json& summary)> check;
};

const std::vector<ToggleCase> kToggleCases = {
    {"VisionOff",
     {"--vision", "off"},
     [](const json& s) {
       EXPECT_EQ(s["marbles"].value("mapped", -1), 0);
       EXPECT_TRUE(s["marbles"]["false_mapped"].is_null());
       EXPECT_EQ(s["mission"].value("camera_frames", -1.0), 0.0);
     }},
    {"CollectOff",
     {"--collect", "off"},
     [](const json& s) {
       EXPECT_GE(s["marbles"].value("mapped", 0), 3);
       EXPECT_EQ(s["mission"].value("marbles_fetched", -1.0), 0.0);
     }},
    {"RouteGreedy",
     {"--route", "greedy"},
     [](const json& s) { EXPECT_EQ(s["mission"].value("route", "").rfind("greedy", 0), 0u); }},
    {"RouteQLearn",
     {"--route", "qlearn", "--set", "mission.qlearn_episodes=20000"},
     [](const json& s) { EXPECT_EQ(s["mission"].value("route", "").rfind("qlearn", 0), 0u); }},
    {"PlannerStraight", {"--planner", "straight"}, [](const json&) {}},
    {"AvoidanceOff",
     {"--avoidance", "off"},
     [](const json& s) { EXPECT_EQ(s["mission"].value("avoidance_decisions", -1.0), 0.0); }},
    {"LocalizationTruth",
     {"--localization", "truth"},
     [](const json& s) { EXPECT_EQ(s["localization"].value("rmse_m", -1.0), 0.0); }},
    {"LocalizationOdom",
     {"--localization", "odom"},
     [](const json& s) { EXPECT_GT(s["localization"].value("rmse_m", 0.0), 0.0); }},
};

class Toggle : public Scenario, public ::testing::WithParamInterface<ToggleCase> {};

TEST_P(Toggle, RunsToCompletion) {
  const ToggleCase& c = GetParam();
  std::vector<std::string> args{"--seed", "4", "--duration", "600", "--marbles", "4"};
  args.insert(args.end(), c.flags.begin(), c.flags.end());
  runOk(kSmallWorld, tmp_ / "out", args);
  const json s = readJson(tmp_ / "out" / "summary.json");
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("completed", false));
  EXPECT_NE(s.value("exit_reason", ""), "interrupted");
  EXPECT_EQ(s["rooms"].value("visited", -1) + s["rooms"].value("passed", 0) +
                s["mission"].value("nodes_skipped", 0.0),
            s["rooms"].value("total", -2));
  c.check(s);
}

INSTANTIATE_TEST_SUITE_P(Mission, Toggle, ::testing::ValuesIn(kToggleCases),
                         [](const auto& info) { return info.param.name; });

// The fixture maps (a corridor, an L, a maze, a dead end): the mission ends by itself, having
// collected what it saw, without touching a wall.
class FixtureMission : public Scenario, public ::testing::WithParamInterface<std::string> {};

TEST_P(FixtureMission, CompletesWithoutCollision) {
  const std::string map = kSource + "/maps/fixtures/" + GetParam() + ".yaml";
  runOk(map, tmp_ / "out", {"--seed", "2", "--duration", "900", "--marbles", "3"});
  const json s = readJson(tmp_ / "out" / "summary.json");
  EXPECT_EQ(s.value("exit_reason", ""), "mission_complete");
  EXPECT_EQ(s.value("collisions", -1), 0);
  EXPECT_EQ(s["marbles"].value("collected", -1), 3);
  EXPECT_EQ(s["rooms"].value("visited", -1) + s["rooms"].value("passed", 0),
            s["rooms"].value("total", -2));
}

// The same with issue #18's strategies all on (eval mission's issue-18 variant). In the
// corridor the first marble hides the two behind it: frames that counted its shadow as seen
// had the last node passed over with 1 of 3 collected.
TEST_P(FixtureMission, CompletesWithoutCollisionWithIssue18Strategies) {
  const std::string map = kSource + "/maps/fixtures/" + GetParam() + ".yaml";
  runOk(map, tmp_ / "out",
        {"--seed", "2", "--duration", "900", "--marbles", "3", "--set", "mission.view_turns=true",
         "--set", "mission.skip_seen_nodes=true", "--set", "mission.fetch_on_the_way=true", "--set",
         "mission.look_turn_rate_rad_s=1.6", "--set", "mission.frame_rate_turning_hz=5", "--set",
         "mission.fetch_min_observations_at_end=1"});
  const json s = readJson(tmp_ / "out" / "summary.json");
  EXPECT_EQ(s.value("exit_reason", ""), "mission_complete");
  EXPECT_EQ(s.value("collisions", -1), 0);
  EXPECT_EQ(s["marbles"].value("collected", -1), 3);
  const Csv marbles = readCsv(tmp_ / "out" / "marbles.csv");
  for (const auto& row : marbles.rows) EXPECT_EQ(row.at(3), "1") << "marble " << row.at(0);
}

INSTANTIATE_TEST_SUITE_P(Mission, FixtureMission,
                         ::testing::Values("corridor", "l_room", "maze", "dead_end"));

// A scan-like map (what a real SLAM map looks like next to a drawn one): smallworld with ragged
// walls, holes in them, clutter specks in free space, grey levels, unknown all around and a
// non-zero origin. The mission must still finish without touching anything.
void writeScanLikeMap(const fs::path& png, const fs::path& yaml, unsigned seed) {
  const cv::Mat clean = cv::imread(kSource + "/maps/smallworld.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(clean.empty());
  std::mt19937 rng(seed);
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  cv::Mat wall = clean < 128, grown;
  cv::dilate(wall, grown, cv::Mat::ones(3, 3, CV_8U));
  cv::Mat out(clean.size(), CV_8U);
  for (int r = 0; r < clean.rows; ++r)
    for (int c = 0; c < clean.cols; ++c) {
      bool is_wall = wall.at<uchar>(r, c) != 0;
      if (!is_wall && grown.at<uchar>(r, c) && chance(0.35)) is_wall = true;  // ragged
      if (is_wall && chance(0.01)) is_wall = false;                           // holes
      out.at<uchar>(r, c) = is_wall ? (chance(0.8) ? 0 : 100) : 254 - static_cast<int>(rng() % 20);
    }
  for (int k = 0; k < clean.rows * clean.cols / 4000; ++k)  // clutter specks, 1 or 3x3 cells
    cv::circle(out, {static_cast<int>(rng() % clean.cols), static_cast<int>(rng() % clean.rows)},
               static_cast<int>(rng() % 2), cv::Scalar(0), cv::FILLED);
  cv::copyMakeBorder(out, out, 40, 40, 60, 60, cv::BORDER_CONSTANT, cv::Scalar(205));
  ASSERT_TRUE(cv::imwrite(png.string(), out));
  writeFile(yaml, "image: " + png.filename().string() +
                      "\nresolution: 0.05\norigin: [-12.3, -7.8, 0.0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST_F(Scenario, MissionCompletesOnAScanLikeMap) {
  const fs::path yaml = tmp_ / "scanlike.yaml";
  writeScanLikeMap(tmp_ / "scanlike.png", yaml, 11);
  runOk(yaml.string(), tmp_ / "out", {"--seed", "3", "--duration", "900", "--marbles", "6"});
  const json s = readJson(tmp_ / "out" / "summary.json");
  EXPECT_EQ(s.value("exit_reason", ""), "mission_complete");
  EXPECT_EQ(s.value("collisions", -1), 0) << s["collision_log"].dump();
  EXPECT_GE(s["marbles"].value("collected", 0), 5);
  EXPECT_GE(s["marbles"].value("mapped_within_0_3m", 0), 5);
  EXPECT_LT(s["localization"].value("rmse_m", 1e9), 0.05);
}

// --video writes an MP4 that OpenCV reads back, one frame per video_frame_interval_s.
TEST_F(Scenario, VideoHasOneFramePerInterval) {
  const fs::path out = tmp_ / "out";
  runOk(kSmallWorld, out,
        {"--duration", "10", "--marbles", "3", "--video", "--set",
         "mission.video_frame_interval_s=0.5"});
  cv::VideoCapture video((out / "video.mp4").string());
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat frame, first;
  while (video.read(frame)) {
    if (frames++ == 0) first = frame.clone();
  }
  EXPECT_EQ(frames, 20);  // t = 0.01 s, 0.51 s, ... 9.51 s
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.rows, 480);
  EXPECT_EQ(first.cols, 1280);  // the 640 x 480 map view beside the 640 x 480 camera view
  EXPECT_FALSE(fs::exists(out / ".video.partial.mp4"));
}

// --gui without a display: one clear line and exit 2, never an abort, nothing written.
TEST_F(Scenario, GuiWithoutADisplayIsBadInput) {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  const fs::path out = tmp_ / "out";
  const ProcessResult r =
      marblebot({"run", "--map", kSmallWorld, "--out", out.string(), "--gui", "--duration", "5"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--gui"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("display"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// ---------------------------------------------------------------- 5. Ctrl-C

class Interrupt : public Scenario, public ::testing::WithParamInterface<int> {};

TEST_P(Interrupt, WritesAnIncompleteSummaryAndExitsOne) {
  const fs::path out = tmp_ / "out";
  Child child({"run", "--map", kBigWorld, "--duration", "100000", "--out", out.string(), "--quiet"},
              tmp_);
  ASSERT_TRUE(child.started());
  // The run makes its temporary folder beside --out after its signal handlers are in place: on
  // a loaded machine, wait for that rather than signal a process that is still loading the map.
  // Then let it drive a while.
  const auto started = std::chrono::steady_clock::now();
  while (!stagingFolderExists(tmp_, "out") && std::chrono::steady_clock::now() - started < 20s)
    std::this_thread::sleep_for(10ms);
  // Usually past the mission's setup (rooms, route) and into the ticks; a signal during the
  // setup must give a valid summary too (sim time 0).
  std::this_thread::sleep_for(3000ms);
  child.signal(GetParam());
  const ProcessResult r = child.wait(30s);
  ASSERT_FALSE(r.timed_out) << "did not stop within 30 s of the signal; killed";
  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const json s = readJson(out / "summary.json");
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s.value("completed", true), false);
  EXPECT_EQ(s.value("exit_reason", ""), "interrupted");
  const double sim_time = s.value("sim_time_s", -1.0);
  EXPECT_GE(sim_time, 0.0);
  EXPECT_LT(sim_time, 100000.0);
  EXPECT_NEAR(s.value("ticks", 0) * 0.01, sim_time, 1e-6);
  const double rate_hz = 10.0;  // output.trajectory_rate_hz default
  const double last_t = lastTrajectoryTime(out / "trajectory.csv");
  EXPECT_LE(std::abs(last_t - sim_time), 1.0 / rate_hz + 1e-9)
      << "trajectory ends at " << last_t << " s, summary says " << sim_time << " s";
  for (const auto& name : kRunFiles) EXPECT_TRUE(fs::exists(out / name)) << name;
}

INSTANTIATE_TEST_SUITE_P(Run, Interrupt, ::testing::Values(SIGINT, SIGTERM), [](const auto& info) {
  return std::string(info.param == SIGINT ? "Sigint" : "Sigterm");
});

// ---------------------------------------------------------------- 6. --help, --version

TEST_F(Scenario, HelpAndVersion) {
  const ProcessResult help = marblebot({"--help"});
  EXPECT_EQ(help.exit_code, 0) << describe(help);
  EXPECT_NE(help.out.find("run"), std::string::npos) << help.out;
  EXPECT_TRUE(help.err.empty()) << help.err;

  const ProcessResult version = marblebot({"--version"});
  EXPECT_EQ(version.exit_code, 0) << describe(version);
  EXPECT_NE(version.out.find("marblebot"), std::string::npos) << version.out;
  EXPECT_NE(version.out.find("0.1.0"), std::string::npos) << version.out;
  EXPECT_TRUE(version.err.empty()) << version.err;

  const ProcessResult run_help = marblebot({"run", "--help"});
  EXPECT_EQ(run_help.exit_code, 0) << describe(run_help);
  for (const char* option : {"--map", "--seed", "--localization", "--set", "--duration", "--out",
                             "--start", "--config", "--marbles", "--quiet"})
    EXPECT_NE(run_help.out.find(option), std::string::npos) << option;
  EXPECT_FALSE(fs::exists(tmp_ / "out"));
}

// DESIGN.md: "--help, --version everywhere".
TEST_F(Scenario, VersionOnASubcommand) {
  const ProcessResult r = marblebot({"run", "--version"});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("marblebot 0.1.0"), std::string::npos) << describe(r);
}

}  // namespace
