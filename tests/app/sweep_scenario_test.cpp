// Scenario tests of `marblebot sweep`, `marblebot report` and the evals that are predefined
// sweeps (issue #15), with the real binary on small maps: every run of a sweep (--jobs 2) is
// the same, byte for byte (timing fields aside), as its command run alone; reruns skip
// finished runs; bad input is exit 2 with one line before any run starts; a run that fails
// later is a row with its error and exit 1; Ctrl-C leaves finished runs intact.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct Result {
  int exit_code = -1;
  std::string err;
};

// Starts marblebot ARGS in `dir` (stdout, stderr to files there); returns its pid.
pid_t start(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> storage{MARBLEBOT_BINARY};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string err = (dir / "stderr.txt").string(), cwd = dir.string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int out_fd = open("/dev/null", O_WRONLY);
    const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out_fd < 0 || err_fd < 0 || chdir(cwd.c_str()) != 0) _exit(126);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

Result finish(pid_t pid, const fs::path& dir, std::chrono::seconds timeout = 240s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return {-1, "timed out"};
    }
    std::this_thread::sleep_for(10ms);
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readFile(dir / "stderr.txt")};
}

Result run(const std::vector<std::string>& args, const fs::path& dir) {
  return finish(start(args, dir), dir);
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// summary.json / localization.json without the fields that differ between identical runs.
json withoutTiming(json j) {
  if (j.is_object()) {
    for (const char* key : {"wall_time_s", "real_time_factor", "profile"}) j.erase(key);
    for (auto& [key, value] : j.items()) value = withoutTiming(value);
  }
  return j;
}

// Every file of `a` equals the same file of `b`, the JSON files timing fields aside.
void expectSameRun(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(a)) names_a.push_back(e.path().filename());
  for (const auto& e : fs::directory_iterator(b)) names_b.push_back(e.path().filename());
  std::sort(names_a.begin(), names_a.end());
  std::sort(names_b.begin(), names_b.end());
  ASSERT_EQ(names_a, names_b) << a;
  for (const std::string& name : names_a) {
    const std::string x = readFile(a / name), y = readFile(b / name);
    if (name.size() > 5 && name.substr(name.size() - 5) == ".json")
      EXPECT_EQ(withoutTiming(json::parse(x)), withoutTiming(json::parse(y))) << a / name;
    else
      EXPECT_TRUE(x == y) << a / name << " differs from " << b / name;
  }
}

// Each run folder under `sweep`/runs against its summary's command made alone.
void expectEveryRunAsAlone(const fs::path& work, const std::string& sweep, int expected_runs) {
  int runs = 0;
  double distance = 0.0;
  for (const auto& entry : fs::directory_iterator(work / sweep / "runs")) {
    const json summary = json::parse(readFile(entry.path() / "summary.json"));
    std::vector<std::string> args = summary.at("command").get<std::vector<std::string>>();
    args.erase(args.begin());  // "marblebot"
    const std::string alone = "alone-" + sweep + "-" + entry.path().filename().string();
    args.insert(args.end(), {"--out", alone, "--quiet"});
    const Result r = run(args, work);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expectSameRun(entry.path(), work / alone);
    distance += summary.at("distance_m").get<double>();
    ++runs;
  }
  EXPECT_EQ(runs, expected_runs);
  EXPECT_GT(distance, 1.0);  // the runs drove: the comparison covers real runs
}

class SweepScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() /
            ("marblebot-sweep-" + std::to_string(getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    fs::create_directories(work_);
    fs::create_directory_symlink(fs::path(MARBLEBOT_SOURCE_DIR) / "maps", work_ / "maps");
  }
  void TearDown() override { fs::remove_all(work_); }
  fs::path work_;
};

const char* kSmallSweep = R"(maps: [maps/smallworld.yaml, maps/fixtures/l_room.yaml]
seeds: {from: 1, to: 3}
duration: 20
marbles: 3
variants:
  - name: vision-on
  - name: vision-off
    modules: {vision: off}
)";

TEST_F(SweepScenario, EveryRunOfAParallelSweepIsTheSameAsItsCommandAloneAndRerunsSkipThem) {
  writeFile(work_ / "sweep.yaml", kSmallSweep);
  const Result first = run({"sweep", "sweep.yaml", "--jobs", "2", "--out", "s"}, work_);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("12 made, 0 already finished, 0 failed of 12 runs"), std::string::npos)
      << first.err;
  const json manifest = json::parse(readFile(work_ / "s" / "manifest.json"));
  ASSERT_EQ(manifest.at("runs").size(), 12u);
  EXPECT_EQ(manifest["runs"][0]["id"], "smallworld_vision-on_1");
  expectEveryRunAsAlone(work_, "s", 12);
  const std::string before = readFile(work_ / "s/runs/l_room_vision-off_2/summary.json");
  const Result again = run({"sweep", "sweep.yaml", "--jobs", "2", "--out", "s"}, work_);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 made, 12 already finished"), std::string::npos) << again.err;
  EXPECT_EQ(readFile(work_ / "s/runs/l_room_vision-off_2/summary.json"), before);
}

// The config a sweep names is copied when the sweep starts, and the runs read the copy: editing
// the file while runs go on changes none of them. A rerun after the edit redoes the runs (their
// command names the new copy); one without an edit skips them.
TEST_F(SweepScenario, TheConfigIsFrozenWhenTheSweepStartsAndAnEditedOneRedoesTheRuns) {
  writeFile(work_ / "cfg.yaml", "marbles:\n  count: 2\n");
  writeFile(work_ / "sweep.yaml",
            "maps: [maps/fixtures/l_room.yaml]\nseeds: [1]\nduration: 10\nconfig: cfg.yaml\n"
            "variants:\n  - name: base\n");
  const auto summary = [this] {
    return json::parse(readFile(work_ / "s/runs/l_room_base_1/summary.json"));
  };
  const auto configArgument = [](const json& s) {
    const std::vector<std::string> args = s.at("command").get<std::vector<std::string>>();
    const auto at = std::find(args.begin(), args.end(), "--config");
    return at != args.end() && at + 1 != args.end() ? *(at + 1) : std::string();
  };
  const Result first = run({"sweep", "sweep.yaml", "--out", "s"}, work_);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string copy = configArgument(summary());
  EXPECT_EQ(copy.rfind("s/configs/cfg-", 0), 0u) << copy;
  EXPECT_EQ(readFile(work_ / copy), "marbles:\n  count: 2\n");
  EXPECT_EQ(summary().at("marbles").at("total"), 2);

  writeFile(work_ / "cfg.yaml", "marbles:\n  count: 3\n");
  const Result edited = run({"sweep", "sweep.yaml", "--out", "s"}, work_);
  ASSERT_EQ(edited.exit_code, 0) << edited.err;
  EXPECT_NE(edited.err.find("1 made, 0 already finished"), std::string::npos) << edited.err;
  EXPECT_EQ(summary().at("marbles").at("total"), 3);
  EXPECT_NE(configArgument(summary()), copy);
  EXPECT_EQ(readFile(work_ / copy), "marbles:\n  count: 2\n");  // the first copy is kept

  const Result again = run({"sweep", "sweep.yaml", "--out", "s"}, work_);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 made, 1 already finished"), std::string::npos) << again.err;
}

TEST_F(SweepScenario, ReportGivesStatisticsPerVariantAndIsTheSameForTheSameRuns) {
  writeFile(work_ / "sweep.yaml", kSmallSweep);
  ASSERT_EQ(run({"sweep", "sweep.yaml", "--jobs", "2", "--out", "s", "--quiet"}, work_).exit_code,
            0);
  ASSERT_EQ(run({"report", "s", "--quiet"}, work_).exit_code, 0);
  ASSERT_EQ(run({"report", "s", "--out", "again", "--quiet"}, work_).exit_code, 0);
  for (const char* file : {"report.md", "report_summary.csv", "report_paired.csv",
                           "report_runs.csv", "report_collected_share.png"})
    EXPECT_EQ(readFile(work_ / "s/report" / file), readFile(work_ / "again" / file)) << file;
  const std::string summary = readFile(work_ / "s/report/report_summary.csv");
  EXPECT_NE(summary.find("collected_share,smallworld,vision-on,3,"), std::string::npos);
  EXPECT_NE(summary.find("collected_share,all maps,vision-off,6,0,0,0,0"), std::string::npos)
      << summary;  // no camera, no marble fetched: every seed 0
  const std::string paired = readFile(work_ / "s/report/report_paired.csv");
  EXPECT_NE(paired.find("mapped_0_3m_share,all maps,vision-off,vision-on,6,"), std::string::npos);
  // Loose runs (no manifest) are found too, their variant named by their options.
  fs::remove(work_ / "s/manifest.json");
  ASSERT_EQ(run({"report", "s", "--out", "loose", "--quiet"}, work_).exit_code, 0);
  EXPECT_NE(readFile(work_ / "loose/report.md").find("12 runs: 12 ok"), std::string::npos);
  EXPECT_NE(readFile(work_ / "loose/report_summary.csv").find("duration=20,marbles=3,vision=off"),
            std::string::npos);
}

TEST_F(SweepScenario, BadInputIsExitTwoWithOneLineBeforeAnyRunStarts) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"maps: [maps/nowhere.yaml]\nseeds: [1]\n", "nowhere.yaml"},
      {"maps: [maps/smallworld.yaml]\nseeds: [1]\nset: [lidar.no_such_key=3]\n", "no_such_key"},
      {"maps: [maps/smallworld.yaml]\nseeds: [1, 2\n", "line"},
      {"maps: [maps/smallworld.yaml]\nseeds: [1]\nvariant: []\n", "variant"},
      {"maps: [maps/smallworld.yaml]\nseeds: [x]\n", "seeds"},
      {"maps: [maps/smallworld.yaml]\nseeds: [1]\nvariants: [{name: a, modules: {vision: "
       "maybe}}]\n",
       "vision"}};
  for (const auto& [text, named] : cases) {
    writeFile(work_ / "bad.yaml", text);
    const Result r = run({"sweep", "bad.yaml", "--out", "bad"}, work_);
    EXPECT_EQ(r.exit_code, 2) << text << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(work_ / "bad")) << text;
  }
}

TEST_F(SweepScenario, ARunThatFailsLaterIsRecordedWithItsErrorAndTheOthersGoOn) {
  // 30 marbles do not fit on the L-room: the run fails when it builds its world.
  writeFile(work_ / "sweep.yaml", R"(maps: [maps/fixtures/l_room.yaml]
seeds: [1]
duration: 10
variants:
  - {name: few, marbles: 2}
  - {name: many, marbles: 30}
)");
  const Result r = run({"sweep", "sweep.yaml", "--jobs", "2", "--out", "s"}, work_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("run l_room_many_1 failed (exit 2)"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(work_ / "s/runs/l_room_few_1/summary.json"));
  const json status = json::parse(readFile(work_ / "s/status/l_room_many_1.json"));
  EXPECT_EQ(status["exit_code"], 2);
  EXPECT_NE(status["error"].get<std::string>().find("marbles.count = 30"), std::string::npos);
  ASSERT_EQ(run({"report", "s", "--quiet"}, work_).exit_code, 0);
  const std::string rows = readFile(work_ / "s/report/report_runs.csv");
  EXPECT_NE(rows.find("l_room_many_1,l_room,many,1,failed,2,\"marblebot: marbles.count = 30"),
            std::string::npos)
      << rows;
  EXPECT_NE(readFile(work_ / "s/report/report.md").find("| l_room_many_1 | failed | 2 |"),
            std::string::npos);
}

TEST_F(SweepScenario, CtrlCStopsTheSweepAndLeavesFinishedRunsIntact) {
  writeFile(work_ / "sweep.yaml", R"(maps: [maps/fixtures/l_room.yaml]
seeds: {from: 1, to: 6}
marbles: 2
variants:
  - {name: short, duration: 5}
  - {name: long, duration: 20000, modules: {route: none}}
)");
  const pid_t pid = start({"sweep", "sweep.yaml", "--jobs", "2", "--out", "s"}, work_);
  // The short runs come first (variant order); the second long one starts once the last short
  // one is done (the first long one takes the other job for a while).
  for (int i = 0; i < 600 && !fs::exists(work_ / "s/logs/l_room_long_2.log"); ++i)
    std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(2s);
  kill(pid, SIGINT);
  const Result r = finish(pid, work_, 60s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  for (int seed = 1; seed <= 6; ++seed) {
    const json s = json::parse(
        readFile(work_ / "s/runs" / ("l_room_short_" + std::to_string(seed)) / "summary.json"));
    EXPECT_TRUE(s["completed"].get<bool>());
  }
  // The running ones stopped without a finished summary (interrupted, or none if the signal
  // came before the run's own handler was set); the rest never started.
  const fs::path stopped = work_ / "s/runs/l_room_long_2/summary.json";
  if (fs::exists(stopped)) {
    EXPECT_EQ(json::parse(readFile(stopped))["exit_reason"], "interrupted");
  }
  EXPECT_FALSE(fs::exists(work_ / "s/runs/l_room_long_6"));
}

std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// Issue #18: each run of eval mission has its oracle tour, and its distance over the oracle's
// is its own distance driven over that tour (to the table's 3 decimals).
void expectEfficiencyAgainstTheOracle(const fs::path& runs_csv) {
  std::stringstream lines(readFile(runs_csv));
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = csvFields(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t distance = column("distance_m"), oracle = column("oracle_tour_m"),
                    ratio = column("distance_over_oracle"), spl = column("spl");
  int rows = 0;
  while (std::getline(lines, line)) {
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    ++rows;
    const double d = std::stod(f[distance]), o = std::stod(f[oracle]);
    EXPECT_GT(o, 0.0) << line;
    EXPECT_NEAR(std::stod(f[ratio]), d / o, 2e-3) << line;
    EXPECT_GE(std::stod(f[spl]), 0.0) << line;
    EXPECT_LE(std::stod(f[spl]), 1.0) << line;
  }
  EXPECT_GT(rows, 0);
}

TEST_F(SweepScenario, EvalMissionAndLocalizationRunsAreTheSameAsTheirCommandsAlone) {
  const Result mission =
      run({"eval", "mission", "--maps", "maps/fixtures/l_room.yaml", "--runs", "2", "--variants",
           "all-on,planner-straight", "--set", "sim.duration_s=30", "--set", "marbles.count=2",
           "--jobs", "2", "--out", "mission", "--quiet"},
          work_);
  ASSERT_EQ(mission.exit_code, 0) << mission.err;
  EXPECT_TRUE(fs::exists(work_ / "mission/mission_runs.csv"));
  EXPECT_TRUE(fs::exists(work_ / "mission/report/report.md"));
  expectEveryRunAsAlone(work_, "mission", 4);
  expectEfficiencyAgainstTheOracle(work_ / "mission/mission_runs.csv");
  EXPECT_TRUE(fs::exists(work_ / "mission/report/report_spl.png"));
  const Result localization = run({"eval",
                                   "localization",
                                   "--map",
                                   "maps/smallworld.yaml",
                                   "--cases",
                                   "tracking,global,kidnapped",
                                   "--runs",
                                   "1",
                                   "--minutes",
                                   "0.5",
                                   "--global-seconds",
                                   "15",
                                   "--kidnap-at",
                                   "10",
                                   "--kidnap-seconds",
                                   "10",
                                   "--jobs",
                                   "2",
                                   "--out",
                                   "localization",
                                   "--quiet"},
                                  work_);
  ASSERT_EQ(localization.exit_code, 0) << localization.err;
  EXPECT_NE(readFile(work_ / "localization/localization_runs.csv").find("kidnapped,1,20.0,"),
            std::string::npos);
  expectEveryRunAsAlone(work_, "localization", 3);
}

}  // namespace
