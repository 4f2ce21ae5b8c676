#pragma once
// Ctrl-C and SIGTERM for the long subcommands (run, wander, openloop, every eval): the first
// signal asks the command to stop at the next tick; it then writes what it has as a valid result
// marked incomplete ("completed": false, exit_reason "interrupted") and exits 1.
#include <atomic>

namespace marblebot::app {

/// Installs the SIGINT and SIGTERM handlers (idempotent) and returns the flag they set.
/// Install before the output folder is made, so a signal never finds a half-made folder.
const std::atomic<bool>* installStopHandlers();

/// True once a stop was requested.
bool stopRequested();

}  // namespace marblebot::app
