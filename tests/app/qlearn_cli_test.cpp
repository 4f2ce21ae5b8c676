// `marblebot qlearn` and `marblebot eval qlearning` run as a user would: bad road maps exit 2
// with one clear line, a small training run writes qlearn.json with the documented keys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string err;
};

// One folder per test process: ctest runs the tests of this program in parallel.
fs::path scratch() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path dir = fs::temp_directory_path() /
                       ("marblebot_qlearn_cli_test_" + test + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Outcome run(const std::string& args) {
  const fs::path err = scratch() / "stderr.txt";
  const std::string command =
      "timeout 120 " + std::string(MARBLEBOT_BINARY) + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(command.c_str());
  Outcome o;
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  o.err = text.str();
  return o;
}

std::string writeMap(const std::string& name, const std::string& text) {
  const fs::path path = scratch() / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kTwoNodes = "  - {id: a, x: 0, y: 0, worth: 5}\n  - {id: b, x: 1, y: 0, worth: 10}\n";

TEST(QlearnCli, UnknownNodeIdExitsTwo) {
  const auto path = writeMap(
      "unknown.yaml", std::string("start: a\nnodes:\n") + kTwoNodes + "edges:\n  - [a, q]\n");
  const Outcome o = run("qlearn --roadmap " + path + " --out " + (scratch() / "o1").string());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.err, ::testing::HasSubstr("unknown node id 'q'"));
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
}

TEST(QlearnCli, DisconnectedExitsTwo) {
  const auto path =
      writeMap("disc.yaml", std::string("start: a\nnodes:\n") + kTwoNodes + "edges: []\n");
  const Outcome o = run("qlearn --roadmap " + path + " --out " + (scratch() / "o2").string());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.err, ::testing::HasSubstr("disconnected"));
}

TEST(QlearnCli, TooLargeExitsTwo) {
  std::string text = "start: n0\nnodes:\n";
  for (int i = 0; i < 25; ++i)
    text += "  - {id: n" + std::to_string(i) + ", x: 0, y: 0, worth: 5}\n";
  text += "edges: []\n";
  const Outcome o = run("qlearn --roadmap " + writeMap("large.yaml", text) + " --out " +
                        (scratch() / "o3").string());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.err, ::testing::HasSubstr("too large: 25 nodes"));
}

TEST(QlearnCli, BadOptionsAndMissingFileExitTwo) {
  EXPECT_EQ(run("qlearn --gamma 1.5 --out " + (scratch() / "o4").string()).exit_code, 2);
  EXPECT_EQ(run("qlearn --alpha-schedule cubic --out " + (scratch() / "o4").string()).exit_code, 2);
  const Outcome missing =
      run("qlearn --roadmap /nonexistent.yaml --out " + (scratch() / "o4").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, ::testing::HasSubstr("/nonexistent.yaml"));
  EXPECT_EQ(run("eval qlearning --alphas 0,0.5 --out " + (scratch() / "o4").string()).exit_code, 2);
}

TEST(QlearnCli, SmallRunWritesTheDocumentedFiles) {
  const std::string text =
      "start: a\nnodes:\n  - {id: a, x: 0, y: 0, worth: 5}\n  - {id: b, x: 1, y: 0, worth: 10}\n"
      "  - {id: c, x: 2, y: 0, worth: 15}\n  - {id: d, x: 1, y: 1, worth: 10}\n"
      "edges:\n  - [a, b]\n  - [b, c]\n  - [b, d]\n  - [c, d]\n";
  const fs::path out = scratch() / "run";
  const Outcome o = run("qlearn --quiet --roadmap " + writeMap("small.yaml", text) +
                        " --episodes 5000 --eval-episodes 500 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::ifstream in(out / "qlearn.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* key : {"optimal_return", "learned_return", "ratio", "episodes", "alpha", "gamma",
                          "epsilon", "route"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["route"].front(), "a");
  EXPECT_EQ(j["route"].size(), 4u);
  EXPECT_NEAR(j["ratio"].get<double>(), 1.0, 1e-9);  // 4 nodes: learned exactly
  EXPECT_TRUE(fs::file_size(out / "learning_curve.png") > 1000);
  EXPECT_TRUE(fs::file_size(out / "learning_curve.csv") > 100);
}

}  // namespace
