// `marblebot sweep FILE` (issue #15): a sweep file expanded into runs, every run's inputs
// checked before any starts (exit 2 with one line), the manifest written, then the runs as
// child processes on this machine (--jobs) or a Slurm job array (--slurm). With --task I the
// file is a manifest.json and only array task I's runs are made (what sweep.sbatch calls).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/eval/sweep.h"
#include "marblebot/eval/sweep_executor.h"
#include "marblebot/eval/sweep_report.h"
#include "marblebot/eval/sweep_slurm.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"
#include "sweep_command.h"

namespace marblebot::app {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string file;
  std::string out_dir;
  int jobs = 0;  // 0: the cores
  bool quiet = false;
  bool slurm = false, submit = false;
  eval::SlurmOptions slurm_options;
  int task = -1;
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void printOutcome(const eval::SweepOutcome& o, const std::string& dir) {
  std::cerr << "marblebot sweep: " << o.succeeded << " made, " << o.skipped << " already finished, "
            << o.failed << " failed";
  if (o.interrupted) std::cerr << ", interrupted (" << o.not_started << " not started)";
  std::cerr << " of " << o.total << " runs; outputs in " << dir << "/ (marblebot report " << dir
            << ")\n";
}

int submitScript(const std::string& script) {
  std::cerr << "marblebot sweep: sbatch " << script << "\n";
  std::cout.flush();
  const pid_t pid = fork();
  if (pid == 0) {
    execlp("sbatch", "sbatch", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) throw RunError("sbatch: cannot start it");
  if (!WIFEXITED(status) || WEXITSTATUS(status) == 127)
    throw RunError("sbatch: not found or killed (is Slurm installed here?)");
  if (WEXITSTATUS(status) != 0)
    throw RunError("sbatch " + script + " failed with exit code " +
                   std::to_string(WEXITSTATUS(status)));
  return 0;
}

int writeSlurmJob(const SweepOptions& o, const std::vector<eval::SweepRun>& runs,
                  const std::string& dir, OutputDirectory& out) {
  const std::string absolute_dir = fs::absolute(dir).lexically_normal().string();
  fs::create_directories(fs::path(dir) / "slurm");
  const int tasks =
      eval::slurmTaskCount(static_cast<int>(runs.size()), o.slurm_options.runs_per_task);
  const std::string name = "marblebot-" + fs::path(o.file).stem().string();
  out.writeText("sweep.sbatch",
                eval::sbatchScript(name, tasks, o.slurm_options, eval::currentExecutable(),
                                   absolute_dir, fs::current_path().string()));
  out.publish();
  const std::string script = (fs::path(dir) / "sweep.sbatch").string();
  std::cerr << "marblebot sweep: " << runs.size() << " runs in " << tasks
            << " array tasks: " << script << "\n";
  return o.submit ? submitScript(script) : 0;
}

int runTask(const SweepOptions& o) {
  const std::vector<eval::SweepRun> all = eval::parseManifestJson(readText(o.file), o.file);
  const auto [first, last] =
      eval::slurmTaskRange(o.task, o.slurm_options.runs_per_task, static_cast<int>(all.size()));
  const std::vector<eval::SweepRun> runs(all.begin() + first, all.begin() + last);
  const std::string dir = fs::path(o.file).parent_path().string();
  const eval::SweepOutcome outcome = executeRuns(runs, dir.empty() ? "." : dir, 1, true);
  if (!o.quiet) printOutcome(outcome, dir);
  return outcome.failed > 0 || outcome.interrupted ? 1 : 0;
}

int runSweep(const SweepOptions& o) {
  if (o.jobs < 0) throw InputError("--jobs " + std::to_string(o.jobs) + ": expected 1 or more");
  o.slurm_options.validate();
  if (o.task >= 0) return runTask(o);
  const eval::SweepSpec spec = eval::readSweepFile(o.file);
  std::vector<eval::SweepRun> runs = eval::expandSweep(spec);
  prepareCommands(runs, o.file);
  const std::string dir = !o.out_dir.empty()      ? o.out_dir
                          : !spec.out_dir.empty() ? spec.out_dir
                                                  : "out/sweep-" + fs::path(o.file).stem().string();
  // The sweep folder is locked while this sweep writes it (a second sweep into it is refused);
  // the manifest is published at once, each run publishes its own folder as it ends.
  std::vector<std::string> owned{"manifest.json", "manifest.csv"};
  if (o.slurm) owned.push_back("sweep.sbatch");
  OutputDirectory out(dir, owned);
  freezeConfigs(runs, dir);
  writeManifest(runs, out);
  if (o.slurm) return writeSlurmJob(o, runs, dir, out);
  out.publish();
  const eval::SweepOutcome outcome =
      executeRuns(runs, dir, o.jobs > 0 ? o.jobs : defaultJobs(), o.quiet);
  if (!o.quiet) printOutcome(outcome, dir);
  return outcome.failed > 0 || outcome.interrupted ? 1 : 0;
}

}  // namespace

void writeManifest(const std::vector<eval::SweepRun>& runs, const OutputDirectory& out) {
  out.writeText("manifest.json", eval::manifestJson(runs));
  out.writeText("manifest.csv", eval::manifestCsv(runs));
}

void prepareCommands(std::vector<eval::SweepRun>& runs, const std::string& source) {
  std::map<std::string, Config> checked;  // map + variant -> config of its first seed
  for (eval::SweepRun& r : runs) {
    try {
      const RunOptions options = parseRunArguments(r.args);
      const std::string key = r.map + "\n" + r.variant;
      if (!checked.count(key)) checked[key] = prepareRun(options).config;
      Config config = checked[key];
      config.sim.seed = r.seed;
      r.command = runCommandLine(options, config);
    } catch (const InputError& e) {
      throw InputError(source + ": run " + r.id + ": " + e.what());
    }
  }
}

int defaultJobs() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

eval::SweepOutcome executeRuns(
    const std::vector<eval::SweepRun>& runs, const std::string& dir, int jobs, bool quiet,
    const std::function<void(const eval::SweepRun&, const eval::RunStatus&)>& on_made) {
  eval::SweepExecution e;
  e.binary = eval::currentExecutable();
  e.sweep_dir = dir;
  e.jobs = jobs;
  e.show_progress = !quiet && stderrIsTerminal();
  e.on_finished = [&e, &on_made](const eval::SweepRun& r, const eval::RunStatus& s) {
    if (on_made) on_made(r, s);
    if (s.exit_code == 0) return;
    std::cerr << (e.show_progress ? "\n" : "") << "marblebot sweep: run " << r.id
              << " failed (exit " << s.exit_code << "): " << s.error << "\n";
  };
  return eval::executeSweep(runs, e);
}

std::string readTextFile(const std::string& path) {
  return readText(path);
}

namespace {

// DIR/configs/<stem>-<fingerprint>.yaml holding `text`, written once (to a temporary file
// renamed into place, so a run never reads half a file); its path.
std::string frozenConfigPath(const std::string& dir, const std::string& source,
                             const std::string& text) {
  // deriveSeed is FNV-1a mixed by splitmix64: a fingerprint stable across machines and builds.
  char fingerprint[17];
  std::snprintf(fingerprint, sizeof fingerprint, "%016llx",
                static_cast<unsigned long long>(deriveSeed(0, text)));
  const fs::path folder = fs::path(dir) / "configs";
  const fs::path path = folder / (fs::path(source).stem().string() + "-" + fingerprint + ".yaml");
  std::error_code error;
  fs::create_directories(folder, error);
  if (fs::is_regular_file(path, error) && readText(path.string()) == text) return path.string();
  const fs::path temporary = folder / (path.filename().string() + ".tmp");
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out.flush()) throw RunError(temporary.string() + ": cannot be written");
  }
  fs::rename(temporary, path, error);
  if (error) throw RunError(path.string() + ": cannot be written (" + error.message() + ")");
  return path.string();
}

// Replaces the path after every "--config" in `args` by its frozen copy.
void pointAtCopies(std::vector<std::string>& args,
                   const std::map<std::string, std::string>& copies) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--config") args[i + 1] = copies.at(args[i + 1]);
}

}  // namespace

void freezeConfigs(std::vector<eval::SweepRun>& runs, const std::string& dir) {
  std::map<std::string, std::string> copies;  // as given -> frozen copy
  for (const eval::SweepRun& r : runs)
    for (std::size_t i = 0; i + 1 < r.args.size(); ++i) {
      if (r.args[i] != "--config" || copies.count(r.args[i + 1])) continue;
      const std::string& given = r.args[i + 1];
      const std::string resolved = resolveDataPath(given);
      std::error_code error;
      if (!fs::is_regular_file(resolved, error))
        throw InputError("--config " + given + ": not a readable file");
      copies[given] = frozenConfigPath(dir, resolved, readText(resolved));
    }
  for (eval::SweepRun& r : runs) {
    pointAtCopies(r.args, copies);
    pointAtCopies(r.command, copies);
  }
}

void writeEvalReport(const std::string& dir) {
  const std::string out_dir = (fs::path(dir) / "report").string();
  const eval::ReportRuns runs = eval::collectReportRuns(dir, out_dir);
  OutputDirectory out(out_dir, {});
  eval::writeSweepReport(runs, "", out);
  out.publish();
}

Subcommand addSweepCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Maps x seeds x variants as independent runs, in parallel or on Slurm; resumable");
  auto options = std::make_shared<SweepOptions>();
  SweepOptions& o = *options;
  eval::SlurmOptions& s = o.slurm_options;
  cmd->add_option("FILE", o.file, "Sweep file (YAML); with --task: the sweep's manifest.json")
      ->required();
  cmd->add_option("--out", o.out_dir, "Sweep folder [the file's out:, else out/sweep-<stem>]");
  cmd->add_option("--jobs", o.jobs, "Runs at once on this machine [the cores]");
  cmd->add_flag("--quiet", o.quiet, "No progress line or closing message");
  cmd->add_flag("--slurm", o.slurm, "Write sweep.sbatch, a Slurm job array, instead of running");
  cmd->add_flag("--submit", o.submit, "With --slurm: submit it with sbatch");
  cmd->add_option("--partition", s.partition, "With --slurm: the partition");
  cmd->add_option("--time", s.time, "With --slurm: time limit per array task (e.g. 1:00:00)");
  cmd->add_option("--mem", s.memory, "With --slurm: memory per array task (e.g. 2G)");
  cmd->add_option("--runs-per-task", s.runs_per_task, "Runs per array task")->capture_default_str();
  cmd->add_option("--max-running", s.max_running, "With --slurm: array tasks at once (%K)");
  cmd->add_option("--sbatch-arg", s.extra,
                  "With --slurm: one more #SBATCH argument, e.g. --sbatch-arg=--wait");
  cmd->add_option("--task", o.task, "Make array task I's runs of the manifest FILE")
      ->check(CLI::NonNegativeNumber);
  return {cmd, [options] { return runSweep(*options); }};
}

}  // namespace marblebot::app
