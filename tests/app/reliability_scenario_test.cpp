// Issue #17, as a hostile but fair user: every case of "What was found" run against the real
// binary. Bad input anywhere (map geometry, config keys, scripts, road maps, PNG bytes, seeds)
// is exit 2 with one line naming it and nothing written; earlier outputs survive a failing
// run; unwritable outputs are found before the simulation; a side file never replaces a
// device or a folder; a second writer into a folder is refused; every long subcommand writes a
// valid, incomplete result on SIGINT / SIGTERM.
// MARBLEBOT_TEST_BINARY=<older build> runs the same tests against the code before a fix.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "png_writer.h"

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
const std::string kEmptyBoxPng = kSource + "/maps/fixtures/empty_box.png";
const std::vector<std::string> kRunFiles = {"summary.json", "trajectory.csv",  "marbles.csv",
                                            "overview.png", "groundtruth.tum", "estimate.tum",
                                            "config.yaml"};

class Reliability : public marblebot_test::ChildProcessTest {
 protected:
  Reliability() : ChildProcessTest("reliability") {}
  /// A map YAML beside a copy of the empty box image, with `keys` after `image:`.
  std::string mapYaml(const std::string& name, const std::string& keys) {
    fs::copy_file(kEmptyBoxPng, tmp_ / (name + ".png"), fs::copy_options::overwrite_existing);
    writeFile(tmp_ / (name + ".yaml"), "image: " + name + ".png\n" + keys);
    return path(name + ".yaml");
  }
};

// Exit 2, one line on stderr starting "marblebot: " that names every `names`, no crash noise,
// nothing on stdout.
// The binary under test is built like this test: under ASan, resident memory says little.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif

void expectOneLineBadInput(const ProcessResult& r, const std::vector<std::string>& names) {
  SCOPED_TRACE(describe(r));
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "expected exactly one line";
  EXPECT_EQ(r.err.rfind("marblebot: ", 0), 0u);
  for (const std::string& name : names)
    EXPECT_NE(r.err.find(name), std::string::npos) << "stderr does not name '" << name << "'";
  for (const char* noise : {"libpng", "internal error", "Aborted", "terminate called", "Sanitizer",
                            "runtime error", "bad_alloc"})
    EXPECT_EQ(r.err.find(noise), std::string::npos) << noise;
}

// A 5-second run with 3 marbles (they fit in the smallest fixture); `extra` may give its own
// --duration or --marbles instead (an option given twice is a command-line error).
std::vector<std::string> shortRun(const std::string& map, const std::string& out,
                                  std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run", "--map", map, "--out", out, "--quiet"};
  const auto given = [&](const char* flag) {
    return std::find(extra.begin(), extra.end(), flag) != extra.end();
  };
  if (!given("--duration")) args.insert(args.end(), {"--duration", "5"});
  if (!given("--marbles")) args.insert(args.end(), {"--marbles", "3"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// ---------------------------------------------------------------- map geometry

struct MapCase {
  std::string name, keys;
  std::vector<std::string> names;  ///< what the line must say
};

class MapGeometry : public Reliability, public ::testing::WithParamInterface<MapCase> {};

// Resolution 1e9 and an origin of +-1e300 aborted inside Box2D; 1e8 ran with metre jumps;
// 100 / 1e3 / 1e5 m per pixel ran out of memory.
TEST_P(MapGeometry, IsRefusedWithTheLimitInTheMessage) {
  const MapCase& c = GetParam();
  const std::string yaml = mapYaml("map", c.keys);
  const fs::path out = tmp_ / "out";
  const ProcessResult r = marblebot(shortRun(yaml, out.string()), 30s);
  std::vector<std::string> names = c.names;
  names.push_back("map.yaml");
  expectOneLineBadInput(r, names);
  EXPECT_FALSE(fs::exists(out));
}

const MapCase kMapCases[] = {
    {"Resolution1e9",
     "resolution: 1e9\norigin: [0, 0, 0]\n",
     {"resolution", "1000000000", "[0.005, 1]"}},
    {"Resolution100", "resolution: 100\norigin: [0, 0, 0]\n", {"resolution", "100", "[0.005, 1]"}},
    {"Resolution1e3", "resolution: 1000\norigin: [0, 0, 0]\n", {"resolution", "1000"}},
    {"Resolution1e5", "resolution: 1e5\norigin: [0, 0, 0]\n", {"resolution", "100000"}},
    {"ResolutionTiny", "resolution: 1e-9\norigin: [0, 0, 0]\n", {"resolution", "[0.005, 1]"}},
    {"OriginPlus1e300", "resolution: 0.05\norigin: [1e300, 0, 0]\n", {"origin", "10000"}},
    {"OriginMinus1e300", "resolution: 0.05\norigin: [0, -1e300, 0]\n", {"origin", "10000"}},
    {"Origin1e8", "resolution: 0.05\norigin: [1e8, 1e8, 0]\n", {"origin", "100000000", "10000"}},
};

INSTANTIATE_TEST_SUITE_P(Run, MapGeometry, ::testing::ValuesIn(kMapCases),
                         [](const auto& info) { return info.param.name; });

// A 20000 x 20000 PNG took 2 minutes and 6.6 GB before bad_alloc (exit 1): now refused from
// its header, at once.
TEST_F(Reliability, HugePngIsRefusedFromItsHeader) {
  marblebot_test::writeBlankPng(tmp_ / "huge.png", 20000, 20000);
  const ProcessResult r =
      marblebot(shortRun(path("huge.png"), path("out"), {"--set", "map.resolution_m=0.05"}), 60s);
  expectOneLineBadInput(r, {"huge.png", "20000 x 20000", "100000000"});
  // Refused before decoding: the decoded grey image alone would be 400 MB (no timing here:
  // the machines are shared, memory is what tells whether the pixels were read).
  if (!kUnderAddressSanitizer) {  // ASan's shadow and quarantine make resident memory its own
    EXPECT_LT(r.max_rss_kb / 1024.0, 200.0) << "peak resident memory, MB";
  }
}

// A PNG whose chunks and CRCs are fine but whose compressed data is not: libpng printed two or
// three lines, and ours said "not an image".
TEST_F(Reliability, PngWithACorruptDataStreamSaysSoInOneLine) {
  marblebot_test::writePngWithCorruptData(tmp_ / "corrupt.png", 64, 64);
  const ProcessResult r = marblebot(shortRun(path("corrupt.png"), path("out")));
  expectOneLineBadInput(r, {"corrupt.png", "damaged PNG", "data stream"});
  EXPECT_EQ(r.err.find("not an image"), std::string::npos);
}

// ---------------------------------------------------------------- config, script, road map

// Each was an internal error (exit 1) or ran out of memory.
TEST_F(Reliability, ConfigKeyThatIsASequenceIsBadInput) {
  writeFile(tmp_ / "seq.yaml", "[a]: 1\n");
  writeFile(tmp_ / "seq_key.yaml", "lidar:\n  [beams]: 3\n");
  expectOneLineBadInput(marblebot(shortRun(kEmptyBox, path("o"), {"--config", path("seq.yaml")})),
                        {"seq.yaml", "list"});
  expectOneLineBadInput(
      marblebot(shortRun(kEmptyBox, path("o"), {"--config", path("seq_key.yaml")})),
      {"seq_key.yaml", "list"});
}

TEST_F(Reliability, GeodesicCellThatWouldNeedTerabytesIsRefusedUpFront) {
  const ProcessResult r =
      marblebot(shortRun(kSmallWorld, path("out"), {"--set", "rooms.geodesic_cell_m=1e-4"}), 60s);
  expectOneLineBadInput(r, {"rooms.geodesic_cell_m", "0.0001", "MB"});
  if (!kUnderAddressSanitizer) {
    EXPECT_LT(r.max_rss_kb / 1024.0, 500.0)
        << "peak resident memory, MB: allocated before refusing";
  }
}

TEST_F(Reliability, HugeConfigValuesAreOutOfRange) {
  expectOneLineBadInput(
      marblebot(shortRun(kEmptyBox, path("o"), {"--set", "motor.inertia_kg_m2=1e300"})),
      {"motor.inertia_kg_m2", "out of range"});
  expectOneLineBadInput(
      marblebot(shortRun(kEmptyBox, path("o"), {"--set", "wander.cruise_speed_m_s=1e300"})),
      {"wander.cruise_speed_m_s", "out of range"});
}

TEST_F(Reliability, OpenLoopScriptBoundsAreChecked) {
  writeFile(tmp_ / "long.yaml", "commands:\n  - {move_m: 1, duration_s: 1e7}\n");
  writeFile(tmp_ / "late.yaml", "commands:\n  - {move_m: 1, duration_s: 2, start_s: 1e300}\n");
  const std::pair<const char*, const char*> scripts[] = {{"long.yaml", "(0, 3600] s"},
                                                         {"late.yaml", "86400"}};
  for (const auto& [script, limit] : scripts) {
    SCOPED_TRACE(script);
    const ProcessResult r = marblebot(
        {"openloop", "--script", path(script), "--map", kEmptyBox, "--out", path("out"), "--quiet"},
        60s);
    expectOneLineBadInput(r, {script, limit});
    EXPECT_FALSE(fs::exists(tmp_ / "out"));
  }
}

TEST_F(Reliability, RoadMapThatIsAFolderOrHasHugeCoordinatesIsBadInput) {
  fs::create_directories(tmp_ / "a_folder");
  expectOneLineBadInput(marblebot({"qlearn", "--roadmap", path("a_folder"), "--out", path("q")}),
                        {"a_folder", "not a regular file"});
  writeFile(tmp_ / "far.yaml",
            "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n"
            "  - {id: b, x: 1e308, y: -1e308, worth: 10}\nedges:\n  - [a, b]\n");
  expectOneLineBadInput(marblebot({"qlearn", "--roadmap", path("far.yaml"), "--out", path("q")}),
                        {"far.yaml", "nodes[1].x", "1e+06"});
  EXPECT_FALSE(fs::exists(tmp_ / "q"));
}

// ---------------------------------------------------------------- seeds

class NegativeSeed : public Reliability,
                     public ::testing::WithParamInterface<std::vector<std::string>> {};

// "--seed -1" silently became 2^64 - 1 everywhere but `run`.
TEST_P(NegativeSeed, IsRefusedByEverySubcommand) {
  std::vector<std::string> args = GetParam();
  const std::string flag = args[args.size() - 2];  // --seed or --first-seed
  args.insert(args.end(), {"--out", path("out")});
  expectOneLineBadInput(marblebot(args, 30s), {flag, "-1"});
  EXPECT_FALSE(fs::exists(tmp_ / "out"));
}

INSTANTIATE_TEST_SUITE_P(
    Subcommands, NegativeSeed,
    ::testing::Values(std::vector<std::string>{"run", "--seed", "-1"},
                      std::vector<std::string>{"qlearn", "--seed", "-1"},
                      std::vector<std::string>{"calibrate", "--seed", "-1"},
                      std::vector<std::string>{"camera", "--pose", "1,1,0", "--seed", "-1"},
                      std::vector<std::string>{"openloop", "--script", "x.yaml", "--seed", "-1"},
                      std::vector<std::string>{"wander", "--seed", "-1"},
                      std::vector<std::string>{"eval", "control", "--seed", "-1"},
                      std::vector<std::string>{"eval", "mission", "--seed", "-1"},
                      std::vector<std::string>{"eval", "localization", "--first-seed", "-1"}),
    [](const auto& info) {
      std::string name;
      for (const std::string& a : info.param)
        if (a[0] != '-' && a != "x.yaml" && a != "1,1,0") name += a;
      return name;
    });

// ---------------------------------------------------------------- earlier outputs survive

std::map<std::string, std::string> snapshotFolder(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir))
    files[entry.path().filename().string()] = readFile(entry.path());
  return files;
}

// A valid run into out/keep, then runs with a bad value found after start-up: each deleted
// the previous run's files before it failed.
TEST_F(Reliability, AFailingRunLeavesThePreviousOutputsUntouched) {
  const fs::path keep = tmp_ / "out" / "keep";
  const ProcessResult first = marblebot(shortRun(kSmallWorld, keep.string(), {"--marbles", "3"}));
  ASSERT_EQ(first.exit_code, 0) << describe(first);
  writeFile(keep / "notes.txt", "the user's own file\n");
  const auto before = snapshotFolder(keep);
  ASSERT_EQ(before.size(), kRunFiles.size() + 1);
  writeFile(tmp_ / "bad.fll", "Engine: broken\nInputVariable: x\n  range: 1 0\n");
  fs::create_directories(tmp_ / "a_folder");
  const std::vector<std::vector<std::string>> failing = {
      {"--marbles", "200"},
      {"--set", "avoidance.rules_file=" + path("bad.fll")},
      {"--set", "localization.min_particles=30000"},
      {"--set", "camera.k1=1e6"},
      {"--carmen-log", path("a_folder")},
      {"--carmen-log", path("no_such_folder/log.txt")}};
  for (const auto& extra : failing) {
    SCOPED_TRACE(extra[0] + " " + extra[1]);
    const ProcessResult r = marblebot(shortRun(kSmallWorld, keep.string(), extra));
    // Each fails for its own reason, named in the one line (not for a clash of options).
    const std::string culprit = extra[1].find("bad.fll") != std::string::npos ? "bad.fll"
                                : extra[0] == "--set"     ? extra[1].substr(0, extra[1].find('='))
                                : extra[0] == "--marbles" ? "marbles"
                                                          : extra[0];
    expectOneLineBadInput(r, {culprit});
    EXPECT_EQ(snapshotFolder(keep), before) << "the previous outputs changed";
  }
  for (const auto& entry : fs::directory_iterator(tmp_ / "out"))
    EXPECT_EQ(entry.path().filename(), "keep") << "left behind: " << entry.path();
}

// A good second run replaces the run's own files and keeps the user's.
TEST_F(Reliability, ASecondRunReplacesItsOwnFilesOnly) {
  const fs::path out = tmp_ / "out";
  ASSERT_EQ(marblebot(shortRun(kEmptyBox, out.string(), {"--video", "--seed", "3"})).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "video.mp4"));
  writeFile(out / "notes.txt", "mine\n");
  ASSERT_EQ(marblebot(shortRun(kEmptyBox, out.string(), {"--seed", "4"})).exit_code, 0);
  EXPECT_EQ(readFile(out / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(out / "video.mp4")) << "a file of the earlier run mixed in";
  EXPECT_EQ(json::parse(readFile(out / "summary.json")).value("seed", 0), 4);
}

// An unwritable --out was found only after the whole simulation.
TEST_F(Reliability, UnwritableOutIsRefusedBeforeTheSimulation) {
  for (const std::string& out :
       std::vector<std::string>{"/proc/marblebot-out", "/proc/self/marblebot-out"}) {
    SCOPED_TRACE(out);
    // A day of simulation takes minutes: a binary that simulated before refusing runs into
    // the child's time limit, which fails the check below (no timing of our own).
    const ProcessResult r = marblebot(
        {"run", "--map", kSmallWorld, "--out", out, "--quiet", "--duration", "86400"}, 120s);
    expectOneLineBadInput(r, {out});
  }
}

// --carmen-log to a folder or a device: the completed run's outputs were lost, and a device
// node was replaced by a regular file (a FIFO stands for the device here).
TEST_F(Reliability, CarmenLogIsNeverRenamedOverAFolderOrADevice) {
  ASSERT_EQ(mkfifo((tmp_ / "fifo").c_str(), 0644), 0);
  fs::create_directories(tmp_ / "a_folder");
  for (const std::string& target : {path("fifo"), path("a_folder")}) {
    SCOPED_TRACE(target);
    // As above: a day-long run that simulated first would run into the child's time limit.
    const ProcessResult r = marblebot(
        shortRun(kEmptyBox, path("out"), {"--duration", "86400", "--carmen-log", target}), 120s);
    expectOneLineBadInput(r, {"--carmen-log", target});
  }
  EXPECT_TRUE(fs::is_fifo(tmp_ / "fifo")) << "the FIFO was replaced";
  EXPECT_TRUE(fs::is_directory(tmp_ / "a_folder"));
  // Over a regular file (an earlier log) it is replaced, and nothing is left beside it.
  writeFile(tmp_ / "log.txt", "old\n");
  ASSERT_EQ(
      marblebot(shortRun(kEmptyBox, path("out"), {"--carmen-log", path("log.txt")})).exit_code, 0);
  EXPECT_NE(readFile(tmp_ / "log.txt").find("ROBOTLASER1"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(tmp_))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

// ---------------------------------------------------------------- two runs, one folder

// One failed and the folder could mix files of both (fixed temporary names).
TEST_F(Reliability, ASecondRunIntoAFolderInUseIsRefused) {
  const fs::path out = tmp_ / "out";
  Child first({"run", "--map", kSmallWorld, "--out", out.string(), "--quiet", "--duration",
               "100000", "--seed", "7"},
              tmp_);
  const auto started = std::chrono::steady_clock::now();
  while (!stagingFolderExists(tmp_, "out") && std::chrono::steady_clock::now() - started < 30s)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(stagingFolderExists(tmp_, "out"));
  const ProcessResult second = marblebot(shortRun(kEmptyBox, out.string(), {"--seed", "8"}));
  expectOneLineBadInput(second, {out.string(), "another marblebot"});
  first.signal(SIGINT);
  const ProcessResult r = first.wait(60s);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  const json s = json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(s.value("seed", 0), 7);
  EXPECT_EQ(s.value("completed", true), false);
  for (const auto& name : kRunFiles) EXPECT_TRUE(fs::exists(out / name)) << name;
}

// ---------------------------------------------------------------- memory

// Peak memory grew 12-15 MB per simulated hour (the trajectory kept, then built as one string):
// now the rows are streamed and the peak of a 3 sim-hour drive is that of a 10 sim-minute one.
TEST_F(Reliability, PeakMemoryDoesNotGrowWithTheDuration) {
  const auto peak_mb = [&](const char* duration) {
    const ProcessResult r =
        marblebot({"run", "--map", kEmptyBox, "--route", "none", "--localization", "odom",
                   "--marbles", "0", "--duration", duration, "--out", path(duration), "--quiet"},
                  300s);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return r.max_rss_kb / 1024.0;
  };
  // Before #17 the trajectory was kept in memory and the CSV built as one string: 12-15 MB
  // more per sim-hour, so 50 more sim-minutes cost about 10 MB; streamed, nothing grows.
  const double short_mb = peak_mb("600"), long_mb = peak_mb("3600");
  EXPECT_GT(short_mb, 10.0) << "the measurement saw no process";
  EXPECT_LT(long_mb - short_mb, 2.0)
      << "peak " << short_mb << " MB after 10 sim-minutes, " << long_mb << " MB after 1 sim-hour";
  EXPECT_GT(fs::file_size(tmp_ / "3600" / "trajectory.csv"), 1'500'000u) << "not vacuous";
}

// ---------------------------------------------------------------- Ctrl-C everywhere

struct LongCommand {
  std::string name;
  std::vector<std::string> args;  ///< without --out
  std::string result;             ///< the file that says completed / exit_reason
};

void PrintTo(const LongCommand& c, std::ostream* os) {
  *os << c.name;
}

class Interrupted : public Reliability,
                    public ::testing::WithParamInterface<std::tuple<LongCommand, int>> {};

// wander and eval mission died at once with the folder emptied; every long command now stops
// at the next tick and writes a valid, incomplete result, exit 1.
TEST_P(Interrupted, WritesAValidIncompleteResultAndExitsOne) {
  const auto& [command, sig] = GetParam();
  // 20 commands of 3000 s (60000 sim s): the open-loop run lasts far longer than the 2 s
  // before the signal even on an idle machine (one 3000 s command had ended in under 2 s).
  std::string script = "commands:\n  - {move_m: 1, duration_s: 3000, start_s: 1}\n";
  for (int k = 1; k < 20; ++k) script += "  - {move_m: 0.1, duration_s: 3000}\n";
  writeFile(tmp_ / "script.yaml", script);
  std::vector<std::string> args = command.args;
  args.insert(args.end(), {"--out", path("out")});
  Child child(args, tmp_);
  const auto started = std::chrono::steady_clock::now();
  while (!stagingFolderExists(tmp_, "out") && std::chrono::steady_clock::now() - started < 30s)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(2s);
  child.signal(sig);
  const ProcessResult r = child.wait(60s);
  ASSERT_FALSE(r.timed_out) << "did not stop within 60 s of the signal";
  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  const fs::path result = tmp_ / "out" / command.result;
  ASSERT_TRUE(fs::exists(result)) << describe(r);
  const json j = json::parse(readFile(result));
  EXPECT_EQ(j.value("completed", true), false) << j.dump();
  EXPECT_EQ(j.value("exit_reason", ""), "interrupted") << j.dump();
}

const LongCommand kLongCommands[] = {
    {"Wander", {"wander", "--quiet", "--duration", "100000"}, "summary.json"},
    {"Openloop",
     {"openloop", "--quiet", "--script", "script.yaml", "--map", kSmallWorld},
     "summary.json"},
    {"EvalMission",
     {"eval", "mission", "--quiet", "--runs", "1", "--maps", kBigWorld, "--variants", "all-on"},
     "status.json"},
    {"EvalLocalization",
     {"eval", "localization", "--quiet", "--cases", "soak", "--minutes", "1440"},
     "status.json"},
    {"EvalFuzzy",
     {"eval", "fuzzy", "--quiet", "--runs", "1", "--minutes", "600", "--maps", kSmallWorld},
     "status.json"},
    {"EvalControl", {"eval", "control", "--quiet", "--seeds", "1000"}, "status.json"},
};

INSTANTIATE_TEST_SUITE_P(Commands, Interrupted,
                         ::testing::Combine(::testing::ValuesIn(kLongCommands),
                                            ::testing::Values(SIGINT, SIGTERM)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name +
                                  (std::get<1>(info.param) == SIGINT ? "Sigint" : "Sigterm");
                         });

}  // namespace
