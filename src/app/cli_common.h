#pragma once
// Shared pieces of the marblebot command line.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "marblebot/core/config.h"
#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::app {

/// Where the committed data (maps/, config/) lives: $MARBLEBOT_DATA, else the source tree the
/// binary was built from.
std::string dataDirectory();
/// `path` if it exists as given, else the same path under dataDirectory(), else `path`.
std::string resolveDataPath(const std::string& path);

/// Loads a map (YAML or bare image) found as resolveDataPath(path), a bare image taking the
/// config's map section (resolution, negate, thresholds). Throws InputError naming the file.
LoadedMap loadMapForConfig(const std::string& path, const Config& config);

/// Parses "x,y" or "x,y,theta" (m, m, rad); throws InputError naming the flag.
Pose2 parsePose(const std::string& text, const std::string& flag);

/// Checks every --seed and --first-seed option of `app` and its subcommands, at any depth:
/// an integer in [0, 2^64 - 1] (CLI11 alone turns "-1" into 2^64 - 1 and saturates above).
void addSeedChecks(CLI::App& app);

/// `files` and status.json: the files of an experiment's output folder (eval/interruption.h).
std::vector<std::string> withStatus(std::vector<std::string> files);
/// The shortest text that reads back as the same double (std::to_string keeps 6 decimals).
std::string exactNumberText(double value);

/// True when stderr is a terminal (progress lines are for people, not logs).
bool stderrIsTerminal();

}  // namespace marblebot::app
