#pragma once
// Stopping an experiment on Ctrl-C / SIGTERM (issue #17): each experiment's options carry the
// app's stop flag; an experiment checks it between runs (and hands it to the episodes of long
// runs, which stop at the next tick), returns what it has, and the command writes it with
// status.json saying whether the experiment completed.
#include <atomic>
#include <string>

#include "marblebot/report/output_directory.h"

namespace marblebot::eval {

/// True when `flag` is set (a null flag never is).
inline bool stopRequested(const std::atomic<bool>* flag) {
  return flag != nullptr && flag->load();
}

/// status.json: {"command", "completed", "exit_reason" ("completed" | "interrupted"), "runs"}.
void writeStatus(const OutputDirectory& out, const std::string& command, bool completed,
                 long runs_done);

}  // namespace marblebot::eval
