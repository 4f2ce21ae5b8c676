#pragma once
// Sweeps on a Slurm cluster (issue #15): a job array over the manifest, each array task runs
// its chunk of runs with `marblebot sweep MANIFEST --task I`, which skips finished runs as a
// local sweep does. Nothing but the binary, the maps and a shared folder is needed there.
#include <string>
#include <vector>

namespace marblebot::eval {

struct SlurmOptions {
  int runs_per_task = 1;           ///< runs per array task, run one after the other
  int max_running = 0;             ///< the %K of --array (tasks at once); 0: no limit
  std::string partition;           ///< --partition, if set
  std::string time;                ///< --time per task (Slurm's format, e.g. 0:30:00), if set
  std::string memory;              ///< --mem per task (e.g. 2G), if set
  std::vector<std::string> extra;  ///< more #SBATCH lines' arguments, as given
  void validate() const;           ///< throws InputError naming the option
};

/// Array tasks for `runs` runs of `runs_per_task` each.
int slurmTaskCount(int runs, int runs_per_task);
/// The sbatch script: #SBATCH lines (job name, --array=0-(tasks-1)[%K], output into
/// `sweep_dir`/slurm/, one CPU per task, the options), then `cd working_dir` and
/// `binary sweep sweep_dir/manifest.json --task $SLURM_ARRAY_TASK_ID --runs-per-task K`.
/// Paths should be absolute (the tasks start elsewhere).
std::string sbatchScript(const std::string& job_name, int tasks, const SlurmOptions& options,
                         const std::string& binary, const std::string& sweep_dir,
                         const std::string& working_dir);

/// Runs [first, last) of array task `task` for `runs` runs; empty when past the end.
std::pair<int, int> slurmTaskRange(int task, int runs_per_task, int runs);

}  // namespace marblebot::eval
