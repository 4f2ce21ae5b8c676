#pragma once
// Starting the real marblebot binary from a test: a child process with stdout and stderr in
// files, stdin from /dev/null, a working folder, signals and a timeout.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace marblebot_test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// The binary under test: $MARBLEBOT_TEST_BINARY if set (e.g. an older build, to see a test
/// fail on the code before a fix), else the one built with the tests.
inline std::string marblebotBinary() {
  const char* env = std::getenv("MARBLEBOT_TEST_BINARY");
  return env && *env ? env : MARBLEBOT_BINARY;
}

/// True while a command writes into `parent`/`name`: its temporary folder `.NAME.partial-*`
/// is there (report/output_directory.h).
inline bool stagingFolderExists(const fs::path& parent, const std::string& name) {
  std::error_code ignored;
  for (const auto& entry : fs::directory_iterator(parent, ignored))
    if (entry.path().filename().string().rfind("." + name + ".partial-", 0) == 0) return true;
  return false;
}

struct ProcessResult {
  int exit_code = -1;  ///< -1 unless the process exited normally
  int signal = 0;      ///< the signal that ended it, if any
  bool timed_out = false;
  long max_rss_kb = 0;  ///< the child's peak resident memory
  std::string out, err;
};

inline std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

// A started marblebot process; stdout and stderr go to files in `dir`, stdin is /dev/null.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& dir) {
    static int counter = 0;
    const std::string tag = std::to_string(++counter);
    out_path_ = dir / ("stdout." + tag);
    err_path_ = dir / ("stderr." + tag);
    std::vector<std::string> storage{marblebotBinary()};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : storage) argv.push_back(s.data());
    argv.push_back(nullptr);
    const std::string out = out_path_.string(), err = err_path_.string(), cwd = dir.string();
    pid_ = fork();
    if (pid_ == 0) {  // child: async-signal-safe calls only
      const int in_fd = open("/dev/null", O_RDONLY);
      const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in_fd < 0 || out_fd < 0 || err_fd < 0) _exit(126);
      dup2(in_fd, STDIN_FILENO);
      dup2(out_fd, STDOUT_FILENO);
      dup2(err_fd, STDERR_FILENO);
      if (chdir(cwd.c_str()) != 0) _exit(126);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  bool started() const { return pid_ > 0; }
  void signal(int sig) const { kill(pid_, sig); }

  /// Waits at most `timeout`; on timeout kills the process (SIGKILL) and says so.
  ProcessResult wait(std::chrono::milliseconds timeout) {
    ProcessResult r;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    struct rusage usage {};
    for (;;) {
      const pid_t done = wait4(pid_, &status, WNOHANG, &usage);
      if (done == pid_) break;
      if (done < 0) return r;
      if (std::chrono::steady_clock::now() > deadline) {
        r.timed_out = true;
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(5ms);
    }
    reaped_ = true;
    r.max_rss_kb = usage.ru_maxrss;
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = readFile(out_path_);
    r.err = readFile(err_path_);
    return r;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  fs::path out_path_, err_path_;
};

inline std::string describe(const ProcessResult& r) {
  std::ostringstream text;
  text << "exit " << r.exit_code << ", signal " << r.signal << (r.timed_out ? ", TIMED OUT" : "")
       << "\n--- stdout:\n"
       << r.out << "\n--- stderr:\n"
       << r.err;
  return text.str();
}

/// A fixture for the scenario tests: a fresh folder under the system's temporary folder for each
/// test (kept, and named on stderr, when the test failed), and the binary run in it.
class ChildProcessTest : public ::testing::Test {
 protected:
  /// `tag` names the folders: marblebot-<tag>-XXXXXX.
  explicit ChildProcessTest(std::string tag) : tag_(std::move(tag)) {}
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / ("marblebot-" + tag_ + "-XXXXXX")).string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    tmp_ = pattern;
  }
  void TearDown() override {
    if (HasFailure()) {
      std::cerr << "(kept " << tmp_ << " for inspection)\n";
      return;
    }
    std::error_code ignored;
    fs::remove_all(tmp_, ignored);
  }
  /// `marblebot ARGS...` in the test's folder, waited for at most `timeout`.
  ProcessResult marblebot(const std::vector<std::string>& args,
                          std::chrono::milliseconds timeout = 60s) {
    Child child(args, tmp_);
    EXPECT_TRUE(child.started());
    return child.wait(timeout);
  }
  std::string path(const std::string& name) const { return (tmp_ / name).string(); }

  fs::path tmp_;

 private:
  std::string tag_;
};

}  // namespace marblebot_test
