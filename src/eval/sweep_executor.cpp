// The local process pool of sweeps. The parent blocks SIGCHLD, SIGINT and SIGTERM and takes
// them with sigtimedwait, so a signal can never slip in between a check and a wait; children
// start with the default mask and dispositions, each in its own process group so that a
// terminal's Ctrl-C reaches them only once, through the parent.
#include "marblebot/eval/sweep_executor.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "marblebot/core/error.h"

extern char** environ;

namespace marblebot::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

extern "C" void noteChild(int) {}

// Blocks the signals the pool waits for, restoring the old mask and handler on destruction.
class BlockedSignals {
 public:
  BlockedSignals() {
    sigemptyset(&set_);
    for (int s : {SIGCHLD, SIGINT, SIGTERM}) sigaddset(&set_, s);
    sigprocmask(SIG_BLOCK, &set_, &old_mask_);
    struct sigaction action {};
    action.sa_handler = noteChild;  // a handler, so that SIGCHLD is never discarded
    sigemptyset(&action.sa_mask);
    sigaction(SIGCHLD, &action, &old_child_);
  }
  ~BlockedSignals() {
    sigaction(SIGCHLD, &old_child_, nullptr);
    sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  BlockedSignals(const BlockedSignals&) = delete;
  BlockedSignals& operator=(const BlockedSignals&) = delete;
  /// The next signal within `timeout_s`, or 0.
  int wait(double timeout_s) const {
    timespec timeout{static_cast<time_t>(timeout_s),
                     static_cast<long>((timeout_s - std::floor(timeout_s)) * 1e9)};
    const int s = sigtimedwait(&set_, nullptr, &timeout);
    return s < 0 ? 0 : s;
  }

 private:
  sigset_t set_, old_mask_;
  struct sigaction old_child_ {};
};

std::string lastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

void writeAtomically(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  const fs::path temporary = path.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw RunError(temporary.string() + ": write failed");
  }
  fs::rename(temporary, path);
}

std::string durationText(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  return text;
}

// Spawns `marblebot run ...` for one run: stdin /dev/null, stdout and stderr to its log.
pid_t spawnRun(const SweepRun& run, const SweepExecution& e) {
  const fs::path dir = fs::path(e.sweep_dir);
  const std::string log = (dir / "logs" / (run.id + ".log")).string();
  fs::create_directories(dir / "logs");
  std::vector<std::string> args{e.binary};
  args.insert(args.end(), run.command.begin() + 1, run.command.end());
  args.insert(args.end(), {"--out", (dir / run.out).string(), "--quiet"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGCHLD, SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &files, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
  if (error != 0) throw RunError(e.binary + ": cannot start a run (" + std::strerror(error) + ")");
  return pid;
}

// The pool's state: what waits, what runs, what happened.
class Pool {
 public:
  Pool(const std::vector<SweepRun>& runs, const SweepExecution& e) : e_(e) {
    outcome_.total = static_cast<int>(runs.size());
    for (const SweepRun& r : runs) {
      if (runFinished((fs::path(e.sweep_dir) / r.out).string(), r.command))
        ++outcome_.skipped;
      else
        waiting_.push_back(&r);
    }
  }

  SweepOutcome run() {
    const BlockedSignals signals;
    const auto start = Clock::now();
    launch();
    while (!running_.empty()) {
      const int s = signals.wait(e_.show_progress ? 1.0 : 60.0);
      if (s == SIGINT || s == SIGTERM) stop(s);
      reap();
      if (!outcome_.interrupted) launch();
      progress(false);
    }
    outcome_.not_started = static_cast<int>(waiting_.size());
    outcome_.wall_s = secondsSince(start);
    progress(true);
    return outcome_;
  }

 private:
  struct Running {
    const SweepRun* run;
    Clock::time_point start;
  };

  void launch() {
    while (!outcome_.interrupted && !waiting_.empty() &&
           static_cast<int>(running_.size()) < e_.jobs) {
      const SweepRun* r = waiting_.front();
      waiting_.pop_front();
      running_[spawnRun(*r, e_)] = {r, Clock::now()};
    }
  }

  void stop(int signal) {
    outcome_.interrupted = true;
    for (const auto& [pid, running] : running_) kill(pid, signal);
  }

  void reap() {
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      const auto found = running_.find(pid);
      if (found == running_.end()) continue;
      finish(*found->second.run, status, secondsSince(found->second.start));
      running_.erase(found);
    }
  }

  void finish(const SweepRun& r, int status, double wall_s) {
    RunStatus s;
    s.id = r.id;
    s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    s.wall_time_s = wall_s;
    const fs::path dir(e_.sweep_dir);
    if (s.exit_code != 0) s.error = lastLine((dir / "logs" / (r.id + ".log")).string());
    if (s.exit_code != 0 && s.error.empty()) s.error = "exit code " + std::to_string(s.exit_code);
    writeAtomically(dir / "status" / (r.id + ".json"), runStatusJson(s));
    outcome_.runs_wall_s += wall_s;
    (s.exit_code == 0 ? outcome_.succeeded : outcome_.failed)++;
    done_wall_s_ += wall_s;
    if (e_.on_finished) e_.on_finished(r, s);
  }

  void progress(bool last) const {
    if (!e_.show_progress) return;
    const int made = outcome_.succeeded + outcome_.failed;
    const int done = made + outcome_.skipped;
    std::ostringstream line;
    line << "\rsweep: " << done << "/" << outcome_.total << " runs done";
    if (outcome_.skipped) line << " (" << outcome_.skipped << " skipped)";
    line << ", " << outcome_.failed << " failed, " << running_.size() << " running";
    if (made > 0 && !last) {
      const double per_run = done_wall_s_ / made;
      const double left = (waiting_.size() + running_.size() * 0.5) * per_run / e_.jobs;
      line << ", ETA " << durationText(left);
    }
    if (outcome_.interrupted) line << ", stopping";
    std::cerr << line.str() << "   " << (last ? "\n" : "") << std::flush;
  }

  const SweepExecution& e_;
  SweepOutcome outcome_;
  std::deque<const SweepRun*> waiting_;
  std::map<pid_t, Running> running_;
  double done_wall_s_ = 0.0;
};

}  // namespace

std::string currentExecutable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) throw RunError("cannot find the running executable (/proc/self/exe)");
  return self.string();
}

SweepOutcome executeSweep(const std::vector<SweepRun>& runs, const SweepExecution& execution) {
  MB_ASSERT(execution.jobs >= 1, "a sweep needs at least one job");
  Pool pool(runs, execution);
  return pool.run();
}

}  // namespace marblebot::eval
