#include "marblebot/eval/sweep_slurm.h"

#include <algorithm>
#include <regex>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

// Single quotes for the shell: 'it'\''s'.
std::string shellQuoted(const std::string& text) {
  return "'" + std::regex_replace(text, std::regex("'"), "'\\''") + "'";
}

void checkPlain(const std::string& value, const std::string& option) {
  if (value.find_first_of("\n\r") != std::string::npos)
    throw InputError(option + ": expected one line");
}

}  // namespace

void SlurmOptions::validate() const {
  if (runs_per_task < 1 || runs_per_task > 100000)
    throw InputError("--runs-per-task " + std::to_string(runs_per_task) + ": expected 1 to 100000");
  if (max_running < 0) throw InputError("--max-running: expected 0 (no limit) or more");
  checkPlain(partition, "--partition");
  checkPlain(time, "--time");
  checkPlain(memory, "--mem");
  for (const std::string& e : extra) checkPlain(e, "--sbatch-arg");
}

int slurmTaskCount(int runs, int runs_per_task) {
  return (runs + runs_per_task - 1) / runs_per_task;
}

std::pair<int, int> slurmTaskRange(int task, int runs_per_task, int runs) {
  const long first = static_cast<long>(task) * runs_per_task;
  if (task < 0 || first >= runs) return {0, 0};
  return {static_cast<int>(first), static_cast<int>(std::min<long>(runs, first + runs_per_task))};
}

std::string sbatchScript(const std::string& job_name, int tasks, const SlurmOptions& o,
                         const std::string& binary, const std::string& sweep_dir,
                         const std::string& working_dir) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# marblebot sweep as a Slurm job array: one task per " << o.runs_per_task
    << " run(s) of manifest.json; a task skips finished runs, so resubmitting resumes.\n"
    << "#SBATCH --job-name=" << job_name << "\n"
    << "#SBATCH --array=0-" << tasks - 1;
  if (o.max_running > 0) s << "%" << o.max_running;
  s << "\n#SBATCH --output=" << sweep_dir << "/slurm/%A_%a.out\n"
    << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.memory.empty()) s << "#SBATCH --mem=" << o.memory << "\n";
  for (const std::string& e : o.extra) s << "#SBATCH " << e << "\n";
  s << "set -euo pipefail\n"
    << "cd " << shellQuoted(working_dir) << "\n"
    << "exec " << shellQuoted(binary) << " sweep " << shellQuoted(sweep_dir + "/manifest.json")
    << " --task \"$SLURM_ARRAY_TASK_ID\" --runs-per-task " << o.runs_per_task << "\n";
  return s.str();
}

}  // namespace marblebot::eval
