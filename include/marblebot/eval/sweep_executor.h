#pragma once
// Runs a sweep's runs on this machine: up to `jobs` child processes at once, each
// `marblebot run COMMAND --out DIR/runs/<id> --quiet` in its own process group, with its stderr
// in logs/<id>.log. A finished run (runFinished) is skipped; a failing run is recorded in
// status/<id>.json with its exit code and its stderr's last line, and the others go on.
// SIGINT / SIGTERM stop the launching, are forwarded once to the running children (which stop
// at their next tick and write "completed": false), and every finished run stays as it is.
#include <functional>
#include <string>
#include <vector>

#include "marblebot/eval/sweep.h"

namespace marblebot::eval {

struct SweepExecution {
  std::string binary;          ///< the marblebot executable the children run
  std::string sweep_dir;       ///< the runs' folders are relative to it
  int jobs = 1;                ///< children at once, >= 1
  bool show_progress = false;  ///< a progress line on stderr (runs done / total, failures, ETA)
  /// After each run that was made (not after skipped ones), e.g. for per-run lines.
  std::function<void(const SweepRun&, const RunStatus&)> on_finished;
};

struct SweepOutcome {
  int total = 0, skipped = 0, succeeded = 0, failed = 0, not_started = 0;
  bool interrupted = false;
  /// Sum of the children's wall times and the whole execution's wall time (s).
  double runs_wall_s = 0.0, wall_s = 0.0;
};

/// Runs the runs that are not finished yet; returns what happened. Throws RunError when a
/// child cannot be started or the sweep folder cannot be written.
SweepOutcome executeSweep(const std::vector<SweepRun>& runs, const SweepExecution& execution);

/// The path of the running executable (/proc/self/exe).
std::string currentExecutable();

}  // namespace marblebot::eval
