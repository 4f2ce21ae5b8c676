// OutputDirectory and SideFile (issue #17): a run never destroys what it did not make.
#include "marblebot/report/output_directory.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Names in `dir` (sorted), to compare whole folders.
std::vector<std::string> namesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class OutputDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "marblebot-outdir-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    tmp_ = pattern;
    out_ = tmp_ / "out";
  }
  void TearDown() override { fs::remove_all(tmp_); }
  // A finished earlier run: a.txt, summary.json and the user's own notes.txt.
  void earlierRun() {
    fs::create_directories(out_);
    writeFile(out_ / "a.txt", "old a");
    writeFile(out_ / "b.txt", "old b");
    writeFile(out_ / "summary.json", "old summary");
    writeFile(out_ / "notes.txt", "mine");
  }
  fs::path tmp_, out_;
  const std::vector<std::string> owned_{"summary.json", "a.txt", "b.txt"};
};

TEST_F(OutputDirectoryTest, NothingAppearsUntilPublished) {
  {
    OutputDirectory out(out_.string(), owned_);
    out.writeText("a.txt", "new a");
    EXPECT_FALSE(fs::exists(out_));
    EXPECT_EQ(readFile(out.file("a.txt")), "new a");
    out.publish();
  }
  EXPECT_EQ(namesIn(out_), std::vector<std::string>{"a.txt"});
  EXPECT_EQ(namesIn(tmp_), std::vector<std::string>{"out"}) << "staging or lock left behind";
}

TEST_F(OutputDirectoryTest, AnUnpublishedRunLeavesTheEarlierOutputsAsTheyWere) {
  earlierRun();
  {
    OutputDirectory out(out_.string(), owned_);
    out.writeText("a.txt", "new a");
    out.writeText("summary.json", "new summary");
  }  // e.g. an exception: never published
  EXPECT_EQ(readFile(out_ / "a.txt"), "old a");
  EXPECT_EQ(readFile(out_ / "summary.json"), "old summary");
  EXPECT_EQ(namesIn(tmp_), std::vector<std::string>{"out"});
}

TEST_F(OutputDirectoryTest, PublishReplacesOwnedFilesRemovesStaleOnesAndKeepsTheUsers) {
  earlierRun();
  {
    OutputDirectory out(out_.string(), owned_);
    out.writeText("a.txt", "new a");
    out.writeText("summary.json", "new summary");
    fs::create_directories(out.file("runs/x"));
    writeFile(out.file("runs/x/r.txt"), "run x");
    out.publish();
  }
  EXPECT_EQ(readFile(out_ / "a.txt"), "new a");
  EXPECT_EQ(readFile(out_ / "summary.json"), "new summary");
  EXPECT_FALSE(fs::exists(out_ / "b.txt")) << "the earlier run's b.txt would mix two runs";
  EXPECT_EQ(readFile(out_ / "notes.txt"), "mine") << "a file the command does not own";
  EXPECT_EQ(readFile(out_ / "runs/x/r.txt"), "run x");
}

TEST_F(OutputDirectoryTest, ASecondWriterIsRefusedWhileTheFirstHoldsTheFolder) {
  OutputDirectory first(out_.string(), owned_);
  try {
    OutputDirectory second(out_.string(), owned_);
    FAIL() << "a second writer got the folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another marblebot"), std::string::npos) << e.what();
  }
  // A trailing slash names the same folder.
  EXPECT_THROW(OutputDirectory(out_.string() + "/", owned_), InputError);
}

TEST_F(OutputDirectoryTest, TheFolderIsFreeAgainAfterTheFirstWriter) {
  { OutputDirectory first(out_.string(), owned_); }
  EXPECT_NO_THROW(OutputDirectory(out_.string(), owned_));
}

TEST_F(OutputDirectoryTest, UnwritablePlacesAndFilesInTheWayAreInputErrors) {
  writeFile(tmp_ / "a_file", "x");
  EXPECT_THROW(OutputDirectory((tmp_ / "a_file").string(), owned_), InputError);
  EXPECT_THROW(OutputDirectory("/proc/marblebot-out", owned_), InputError);
  EXPECT_THROW(OutputDirectory("/proc/self/marblebot-out", owned_), InputError);
}

TEST_F(OutputDirectoryTest, SideFileIsRenamedOverARegularFileOrNothing) {
  writeFile(tmp_ / "log.txt", "old");
  {
    SideFile log((tmp_ / "log.txt").string(), "--log");
    log.stream() << "new";
    EXPECT_EQ(readFile(tmp_ / "log.txt"), "old") << "replaced before commit";
    log.commit();
  }
  EXPECT_EQ(readFile(tmp_ / "log.txt"), "new");
  {
    SideFile fresh((tmp_ / "fresh.txt").string(), "--log");
    fresh.stream() << "x";
  }  // not committed: nothing is left
  EXPECT_EQ(namesIn(tmp_), std::vector<std::string>{"log.txt"});
}

TEST_F(OutputDirectoryTest, SideFileRefusesFoldersDevicesAndMissingFolders) {
  fs::create_directories(tmp_ / "folder");
  ASSERT_EQ(mkfifo((tmp_ / "fifo").c_str(), 0644), 0);
  for (const fs::path& p :
       {tmp_ / "folder", tmp_ / "fifo", fs::path("/dev/null"), tmp_ / "missing" / "log.txt"}) {
    SCOPED_TRACE(p.string());
    EXPECT_THROW(SideFile(p.string(), "--log"), InputError);
  }
  EXPECT_TRUE(fs::is_fifo(tmp_ / "fifo"));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

}  // namespace
}  // namespace marblebot
