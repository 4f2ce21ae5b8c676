// `marblebot localize` as a user runs it (issue #19, item 3): a run's own CARMEN log replayed
// through the particle filter with the run's seed reproduces the run's filter estimate
// (independent truth: the run's estimate.tum, written by the run, not by localize); its ground
// truth scores the replay as it scored the run; a bad log is exit 2 with one line naming it.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "child_process.h"

namespace {

namespace fs = std::filesystem;
using marblebot_test::describe;
using marblebot_test::ProcessResult;
using marblebot_test::readFile;
using marblebot_test::writeFile;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kSmallWorld = std::string(MARBLEBOT_SOURCE_DIR) + "/maps/smallworld.yaml";

class Localize : public marblebot_test::ChildProcessTest {
 protected:
  Localize() : ChildProcessTest("localize") {}
  // A 60 s mission on smallworld, seed 5, with the particle filter and a CARMEN log.
  json recordRun() {
    const ProcessResult r =
        marblebot({"run", "--map", kSmallWorld, "--seed", "5", "--duration", "60", "--localization",
                   "pf", "--carmen-log", path("run.log"), "--out", path("run"), "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return json::parse(readFile(tmp_ / "run" / "summary.json"));
  }
  std::string startOf(const json& summary) const {
    const json& s = summary.at("start");
    return std::to_string(s[0].get<double>()) + "," + std::to_string(s[1].get<double>()) + "," +
           std::to_string(s[2].get<double>());
  }
};

TEST_F(Localize, ARunsOwnLogWithItsSeedReproducesItsFilterEstimate) {
  const json run = recordRun();
  const std::vector<std::string> common = {"localize",  "--log",     path("run.log"), "--map",
                                           kSmallWorld, "--initial", startOf(run)};
  std::vector<std::string> same = common;
  same.insert(same.end(),
              {"--seed", "5", "--reference", path("run/estimate.tum"), "--out", path("same")});
  const ProcessResult r = marblebot(same);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json replay = json::parse(readFile(tmp_ / "same" / "summary.json"));
  EXPECT_GT(replay.at("scans").get<int>(), 500) << "60 s of 10 Hz scans";
  EXPECT_GT(replay.at("error").at("matched_scans").get<int>(), 500);
  EXPECT_LT(replay.at("error").at("rmse_m").get<double>(), 0.01) << "asked: within 1 cm";
  // The same draws as the run's filter: nearly every scan within a millimetre (a replay with
  // another seed is several mm off, the filter's own spread).
  EXPECT_LT(replay.at("error").at("p95_m").get<double>(), 0.001);
  for (const char* file : {"estimate.tum", "localize.png"})
    EXPECT_GT(fs::file_size(tmp_ / "same" / file), 1000u) << file;

  // Against the run's ground truth the replay scores as the run's own filter did.
  std::vector<std::string> truth = common;
  truth.insert(truth.end(),
               {"--seed", "5", "--reference", path("run/groundtruth.tum"), "--out", path("truth")});
  ASSERT_EQ(marblebot(truth).exit_code, 0);
  const json scored = json::parse(readFile(tmp_ / "truth" / "summary.json"));
  const double run_rmse = run.at("localization").at("rmse_m").get<double>();
  EXPECT_NEAR(scored.at("error").at("rmse_m").get<double>(), run_rmse, 0.005);
  EXPECT_LT(scored.at("error").at("rmse_m").get<double>(), 0.05);
}

TEST_F(Localize, ABadLogIsExitTwoWithOneLineNamingTheLine) {
  recordRun();
  const std::string log = readFile(tmp_ / "run.log");
  std::vector<std::string> lines;
  for (std::size_t at = 0, next; at < log.size(); at = next + 1) {
    next = log.find('\n', at);
    if (next == std::string::npos) next = log.size();
    lines.push_back(log.substr(at, next - at));
  }
  ASSERT_GT(lines.size(), 3u);
  const std::string truncated = lines[0] + "\n" + lines[1] + "\n" + lines[2].substr(0, 200) + "\n";
  std::string nan_range = lines[2];
  const std::size_t count = nan_range.find(" 200 ");  // the beam count, then the first range
  ASSERT_NE(count, std::string::npos) << "200 beams by default";
  const std::size_t first = count + 5, end = nan_range.find(' ', first);
  nan_range.replace(first, end - first, "nan");
  const struct {
    const char* name;
    std::string text;
    const char* says;
  } cases[] = {{"truncated.log", truncated, "truncated.log:3: the line ends before"},
               {"nan.log", lines[0] + "\n" + nan_range + "\n", "nan.log:2: a range 'nan'"},
               {"extra.log", lines[0] + "\n" + lines[1] + " 9\n", "extra.log:2: fields left over"},
               {"empty.log", "# nothing\n", "no ROBOTLASER1 or FLASER line"}};
  for (const auto& c : cases) {
    writeFile(tmp_ / c.name, c.text);
    const ProcessResult r = marblebot({"localize", "--log", path(c.name), "--map", kSmallWorld,
                                       "--global", "--out", path("bad")});
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << describe(r);
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(tmp_ / "bad" / "summary.json")) << c.name;
  }
}

}  // namespace
