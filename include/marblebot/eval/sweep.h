#pragma once
// Sweeps (issue #15): maps x seeds x variants as independent runs, each one `marblebot run`
// in a process of its own (OMPL's seed is process-wide), so every run of a sweep writes the
// same files as the same command run alone.
//
// A sweep file (YAML):
//   maps: [maps/smallworld.yaml, maps/fixtures/l_room.yaml]   # paths as on the command line
//   seeds: [1, 2, 3]            # or {from: 1, to: 20}
//   duration: 120               # sim s per run (optional; else the config's)
//   marbles: 5                  # optional
//   config: my.yaml             # optional, for every run
//   set: [lidar.beams=100]      # optional --set for every run
//   out: out/my-sweep           # optional; --out wins; default out/sweep-<file stem>
//   variants:                   # optional; default one variant "default"
//     - name: vision-on
//     - name: vision-off
//       modules: {vision: off}  # localization, route, planner, avoidance, vision, collect
//       set: [...]              # more --set, after the sweep's
//       config: other.yaml      # instead of the sweep's config
//       duration: 60            # instead of the sweep's
//     - vision-off              # a name alone: one of eval mission's variants
//     - name: global
//       case: global            # a case of eval localization (the wander, the filter)
//       kidnap_at: 120          # case kidnapped only
// Every run gets the id <map stem>_<variant>_<seed> and the folder runs/<id>/ of the sweep
// folder, which also holds manifest.json / manifest.csv (the runs and their commands),
// status/<id>.json (exit code, error, wall time of each run made), logs/<id>.log (its stderr)
// and, with --slurm, sweep.sbatch.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace marblebot::eval {

struct SweepVariant {
  std::string name;
  std::vector<std::string> args;  ///< `run` options of the variant
};

struct SweepSpec {
  std::string source;  ///< the file, for messages
  std::vector<std::string> maps;
  std::vector<std::uint64_t> seeds;
  std::vector<SweepVariant> variants;
  std::string out_dir;  ///< "" unless the file names one
};

/// Reads a sweep file; throws InputError naming the file, the key and what was expected.
SweepSpec readSweepFile(const std::string& path);
/// The same from YAML text (`source` names it in messages).
SweepSpec parseSweepYaml(const std::string& text, const std::string& source);

/// One run of a sweep.
struct SweepRun {
  std::string id;  ///< <map stem>_<variant>_<seed>: stable across reruns
  std::string map, variant;
  std::uint64_t seed = 0;
  std::vector<std::string> args;     ///< `run` options (no --out); the variant's, map and seed
  std::vector<std::string> command;  ///< what the run writes as its command (set by the app)
  std::string out;                   ///< its folder, relative to the sweep folder: runs/<id>
};

/// One run of map file `map` (id <stem>_<variant>_<seed>, folder runs/<id>).
SweepRun makeSweepRun(const std::string& map, const SweepVariant& variant, std::uint64_t seed);

/// Every map x variant x seed, in that order (map-major). Throws InputError when two maps
/// have the same file stem (their ids would clash).
std::vector<SweepRun> expandSweep(const SweepSpec& spec);

/// manifest.json: {"runs": [{id, map, variant, seed, out, command}, ...]}.
std::string manifestJson(const std::vector<SweepRun>& runs);
/// manifest.csv: id,map,variant,seed,out,command (the command joined by spaces).
std::string manifestCsv(const std::vector<SweepRun>& runs);
/// Reads manifestJson's text; throws InputError naming `source` when malformed.
std::vector<SweepRun> parseManifestJson(const std::string& text, const std::string& source);

/// What became of a run the sweep started: status/<id>.json.
struct RunStatus {
  std::string id;
  int exit_code = 0;       ///< the process's exit code; 128 + signal when a signal ended it
  std::string error;       ///< the last line of its stderr when it failed
  double wall_time_s = 0;  ///< wall clock of the process
};
std::string runStatusJson(const RunStatus& status);
/// Reads a status file; nullopt when it is missing or unreadable.
std::optional<RunStatus> readRunStatus(const std::string& path);

/// A finished run: `dir`/summary.json exists, says "completed": true and holds `command`.
bool runFinished(const std::string& dir, const std::vector<std::string>& command);

}  // namespace marblebot::eval
