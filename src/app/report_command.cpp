// `marblebot report DIR` (issue #15): tables and plots of any folder of runs; the work is
// eval/sweep_report.h.
#include <filesystem>
#include <iostream>
#include <memory>

#include "marblebot/eval/sweep_report.h"
#include "marblebot/report/output_directory.h"
#include "subcommand.h"

namespace marblebot::app {
namespace {

struct ReportOptions {
  std::string dir;
  std::string out_dir;  // "" : DIR/report
  std::string baseline;
  bool quiet = false;
};

int runReport(const ReportOptions& o) {
  const std::string out_dir =
      o.out_dir.empty() ? (std::filesystem::path(o.dir) / "report").string() : o.out_dir;
  const eval::ReportRuns runs = eval::collectReportRuns(o.dir, out_dir);
  OutputDirectory out(out_dir, {});
  eval::writeSweepReport(runs, o.baseline, out);
  out.publish();
  int not_ok = 0;
  for (const eval::ReportRun& r : runs.runs) not_ok += r.status != "ok";
  if (!o.quiet)
    std::cerr << "marblebot report: " << runs.runs.size() << " runs (" << not_ok << " not made), "
              << runs.variants.size() << " variants: " << out_dir << "/report.md\n";
  return 0;
}

}  // namespace

Subcommand addReportCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "report", "Tables and plots (mean, sd, 95% CI, paired differences) of a folder of runs");
  auto options = std::make_shared<ReportOptions>();
  ReportOptions& o = *options;
  cmd->add_option("DIR", o.dir, "A sweep folder, an eval's folder, or any folder of runs")
      ->required();
  cmd->add_option("--out", o.out_dir, "Where the report goes [DIR/report]");
  cmd->add_option("--baseline", o.baseline,
                  "The variant the others are paired with [the manifest's first]");
  cmd->add_flag("--quiet", o.quiet, "No closing message");
  return {cmd, [options] { return runReport(*options); }};
}

}  // namespace marblebot::app
