#pragma once
// Shared by `sweep` and the evals that are predefined sweeps.
#include <functional>
#include <string>
#include <vector>

#include "marblebot/eval/sweep.h"
#include "marblebot/eval/sweep_executor.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::app {

/// manifest.json and manifest.csv into `out` (published with it).
void writeManifest(const std::vector<eval::SweepRun>& runs, const OutputDirectory& out);

/// Fills every run's command as the run will write it, checking every run's inputs as `run`
/// does (once per map and variant); throws InputError "SOURCE: run ID: what is wrong".
void prepareCommands(std::vector<eval::SweepRun>& runs, const std::string& source);

/// Copies every config file the runs name (--config) into `dir`/configs/, named by its stem and
/// its content's fingerprint, and points the runs' arguments and commands at the copies: a
/// config edited while the runs go on cannot change the runs made after the edit, and a rerun
/// with an edited config redoes the runs (their command differs). Call once `dir` is locked.
/// Throws InputError for a config that is not a readable file.
void freezeConfigs(std::vector<eval::SweepRun>& runs, const std::string& dir);

/// Makes the runs not finished yet in `dir` with `jobs` children at once (progress on a
/// terminal unless quiet); failures get a line on stderr, `on_made` sees every run made.
eval::SweepOutcome executeRuns(
    const std::vector<eval::SweepRun>& runs, const std::string& dir, int jobs, bool quiet,
    const std::function<void(const eval::SweepRun&, const eval::RunStatus&)>& on_made = {});

/// The cores of this machine (at least 1).
int defaultJobs();

/// The whole of a text file ("" when it cannot be read).
std::string readTextFile(const std::string& path);

/// `marblebot report DIR` into DIR/report/, for the evals that are predefined sweeps.
void writeEvalReport(const std::string& dir);

}  // namespace marblebot::app
