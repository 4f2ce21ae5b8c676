#pragma once
// Shared by `sweep` and the evals that are predefined sweeps.
#include <string>
#include <vector>

#include "marblebot/eval/sweep.h"

namespace marblebot::app {

/// manifest.json and manifest.csv into `dir` (created if needed).
void writeManifest(const std::vector<eval::SweepRun>& runs, const std::string& dir);

}  // namespace marblebot::app
