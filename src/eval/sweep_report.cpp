// The report of a folder of runs: collecting them, their metrics, the statistics per map and
// variant, and the files (see sweep_report.h).
#include "marblebot/eval/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/eval/localization_experiment.h"
#include "marblebot/eval/statistics.h"
#include "marblebot/eval/sweep.h"
#include "marblebot/report/charts.h"

namespace marblebot::eval {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Metrics = std::vector<std::pair<std::string, double>>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::string kAllMaps = "all maps";

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

double numberAt(const Json& j, const char* section, const char* key) {
  const Json* node = section ? (j.contains(section) ? &j.at(section) : nullptr) : &j;
  if (!node || !node->contains(key) || !node->at(key).is_number()) return kNaN;
  return node->at(key).get<double>();
}

double share(double part, double total) {
  return total > 0 ? part / total : kNaN;
}

// The mission's figures only where a mission ran (not the wander of a localization case).
Metrics summaryMetrics(const Json& s) {
  const double marbles = numberAt(s, "marbles", "total");
  Metrics m;
  if (s.contains("mission"))
    m = {{"mission_complete", s.value("exit_reason", "") == "mission_complete" ? 1.0 : 0.0},
         {"collected_share", share(numberAt(s, "marbles", "collected"), marbles)},
         {"mapped_0_3m_share", share(numberAt(s, "marbles", "mapped_within_0_3m"), marbles)},
         {"marble_error_m", numberAt(s, "marbles", "position_error_m")},
         // Against the oracle tour (issue #18), from ground truth by evaluation.
         {"distance_over_oracle", numberAt(s, "efficiency", "distance_over_oracle")},
         {"time_over_oracle", numberAt(s, "efficiency", "time_over_oracle")},
         {"spl", numberAt(s, "efficiency", "spl")},
         {"last_marble_s", numberAt(s, "efficiency", "last_marble_s")}};
  m.insert(m.end(), {{"collisions", numberAt(s, nullptr, "collisions")},
                     {"distance_m", numberAt(s, nullptr, "distance_m")},
                     {"sim_time_s", numberAt(s, nullptr, "sim_time_s")},
                     {"localization_rmse_m", numberAt(s, "localization", "rmse_m")}});
  return m;
}

Metrics localizationMetrics(const LocalizationRun& r) {
  Metrics m{{"pf_rmse_m", r.pf_rmse_m},
            {"pf_p95_m", r.pf_p95_m},
            {"pf_heading_rmse_deg", r.pf_heading_rmse_deg},
            {"odom_final_m", r.odom_final_m}};
  if (r.case_name == "global" || r.case_name == "kidnapped") {
    m.emplace_back("converged", r.converged_s >= 0 ? 1.0 : 0.0);
    m.emplace_back("converged_s", r.converged_s >= 0 ? r.converged_s : kNaN);
  }
  return m;
}

// "vision=off,duration=60" from a command's options other than the map and seed.
std::string variantOfCommand(const std::vector<std::string>& command) {
  std::string name;
  for (std::size_t i = 2; i + 1 < command.size(); i += 2) {
    if (command[i] == "--map" || command[i] == "--seed" || command[i].rfind("--", 0) != 0) continue;
    name += (name.empty() ? "" : ",") + command[i].substr(2) + "=" + command[i + 1];
  }
  return name.empty() ? "default" : name;
}

bool under(const fs::path& path, const fs::path& folder) {
  if (folder.empty()) return false;
  const auto [end, unused] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
  return end == folder.end();
}

// manifest.json and summary.json files under `root`, sorted, none under `skip`.
std::pair<std::vector<fs::path>, std::vector<fs::path>> findFiles(const fs::path& root,
                                                                  const fs::path& skip) {
  std::vector<fs::path> manifests, summaries;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const fs::path p = fs::weakly_canonical(entry.path());
    if (under(p, skip) || !entry.is_regular_file()) continue;
    if (p.filename() == "manifest.json") manifests.push_back(p);
    if (p.filename() == "summary.json") summaries.push_back(p);
  }
  std::sort(manifests.begin(), manifests.end());
  std::sort(summaries.begin(), summaries.end());
  return {manifests, summaries};
}

void statusOfManifestRun(const SweepRun& r, const fs::path& sweep_dir, ReportRun& run) {
  if (runFinished(run.dir, r.command)) {
    run.status = "ok";
    run.metrics = runMetrics(run.dir);
    return;
  }
  const std::optional<RunStatus> status =
      readRunStatus((sweep_dir / "status" / (r.id + ".json")).string());
  run.status = fs::exists(fs::path(run.dir) / "summary.json") ? "interrupted" : "missing";
  if (status && status->exit_code != 0) {
    run.status = "failed";
    run.exit_code = status->exit_code;
    run.error = status->error;
  }
}

ReportRun looseRun(const fs::path& summary, const fs::path& root) {
  ReportRun run;
  const Json s = Json::parse(readText(summary));
  run.dir = summary.parent_path().string();
  run.id = summary.parent_path().lexically_relative(root).string();
  run.map = fs::path(s.value("map", "")).stem().string();
  run.seed = s.value("seed", std::uint64_t{0});
  run.variant = variantOfCommand(s.value("command", std::vector<std::string>{}));
  run.status = s.value("completed", false) ? "ok" : "interrupted";
  if (run.status == "ok") run.metrics = runMetrics(run.dir);
  return run;
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

Metrics runMetrics(const std::string& dir) {
  const fs::path summary = fs::path(dir) / "summary.json";
  Metrics m;
  try {
    m = summaryMetrics(Json::parse(readText(summary)));
  } catch (const Json::exception& e) {
    throw InputError(summary.string() + ": not a run summary (" + e.what() + ")");
  }
  const fs::path localization = fs::path(dir) / "localization.json";
  if (fs::exists(localization)) {
    const Metrics more = localizationMetrics(
        parseLocalizationRunJson(readText(localization), localization.string()));
    m.insert(m.end(), more.begin(), more.end());
  }
  return m;
}

ReportRuns collectReportRuns(const std::string& root_text, const std::string& skip_text) {
  if (!fs::is_directory(root_text)) throw InputError(root_text + ": no such folder");
  const fs::path root = fs::weakly_canonical(root_text);
  const fs::path skip = skip_text.empty() ? fs::path() : fs::weakly_canonical(skip_text);
  const auto [manifests, summaries] = findFiles(root, skip);
  ReportRuns result;
  std::set<fs::path> covered;
  std::set<std::string> seen;
  for (const fs::path& manifest : manifests) {
    for (const SweepRun& r : parseManifestJson(readText(manifest), manifest.string())) {
      ReportRun run{r.id, r.map, r.variant, r.seed, "", 0, "", "", {}};
      run.dir = (manifest.parent_path() / r.out).lexically_normal().string();
      covered.insert(fs::path(run.dir));
      statusOfManifestRun(r, manifest.parent_path(), run);
      if (seen.insert(r.variant).second) result.variants.push_back(r.variant);
      result.runs.push_back(std::move(run));
    }
  }
  std::set<std::string> loose_variants;
  for (const fs::path& summary : summaries)
    if (!covered.count(summary.parent_path())) {
      result.runs.push_back(looseRun(summary, root));
      if (!seen.count(result.runs.back().variant))
        loose_variants.insert(result.runs.back().variant);
    }
  result.variants.insert(result.variants.end(), loose_variants.begin(), loose_variants.end());
  std::sort(result.runs.begin(), result.runs.end(), [](const ReportRun& a, const ReportRun& b) {
    return std::tie(a.map, a.variant, a.seed, a.id) < std::tie(b.map, b.variant, b.seed, b.id);
  });
  return result;
}

namespace {

// The statistics of one metric for one map (or all maps) and variant, and its paired
// difference from the baseline.
struct Cell {
  std::string map, variant, metric;
  SampleStatistics stats, paired;
  bool has_pair = false;
};

class ReportTables {
 public:
  ReportTables(const ReportRuns& runs, std::string baseline) : runs_(runs), baseline_(baseline) {
    for (const ReportRun& r : runs.runs) {
      maps_.insert(r.map);
      for (const auto& [name, value] : r.metrics)
        if (std::find(metrics_.begin(), metrics_.end(), name) == metrics_.end())
          metrics_.push_back(name);
    }
    groups_.assign(maps_.begin(), maps_.end());
    if (groups_.size() > 1) groups_.push_back(kAllMaps);
    for (const std::string& metric : metrics_)
      for (const std::string& map : groups_)
        for (const std::string& variant : runs.variants)
          cells_.push_back(cell(map, variant, metric));
  }
  const std::vector<std::string>& metrics() const { return metrics_; }
  const std::vector<std::string>& groups() const { return groups_; }
  const std::vector<Cell>& cells() const { return cells_; }
  const std::string& baseline() const { return baseline_; }

 private:
  // Values of `metric` of ok runs, by (map, seed).
  std::map<std::pair<std::string, std::uint64_t>, double> values(const std::string& map,
                                                                 const std::string& variant,
                                                                 const std::string& metric) const {
    std::map<std::pair<std::string, std::uint64_t>, double> found;
    for (const ReportRun& r : runs_.runs) {
      if (r.status != "ok" || r.variant != variant || (map != kAllMaps && r.map != map)) continue;
      for (const auto& [name, value] : r.metrics)
        if (name == metric) found[{r.map, r.seed}] = value;
    }
    return found;
  }
  Cell cell(const std::string& map, const std::string& variant, const std::string& metric) const {
    Cell c{map, variant, metric, {}, {}, false};
    const auto mine = values(map, variant, metric);
    std::vector<double> all;
    for (const auto& [key, v] : mine) all.push_back(v);
    c.stats = describeSample(all);
    if (variant == baseline_) return c;
    const auto base = values(map, baseline_, metric);
    std::vector<double> a, b;
    for (const auto& [key, v] : mine)
      if (base.count(key)) a.push_back(v), b.push_back(base.at(key));
    c.has_pair = !a.empty();
    if (c.has_pair) c.paired = pairedDifference(a, b);
    return c;
  }
  const ReportRuns& runs_;
  std::string baseline_;
  std::set<std::string> maps_;
  std::vector<std::string> metrics_, groups_;
  std::vector<Cell> cells_;
};

std::string runsCsv(const ReportRuns& runs, const std::vector<std::string>& metrics) {
  std::ostringstream out;
  out << "id,map,variant,seed,status,exit_code,error";
  for (const std::string& m : metrics) out << ',' << m;
  out << '\n';
  for (const ReportRun& r : runs.runs) {
    std::string error = r.error;
    std::replace(error.begin(), error.end(), '"', '\'');
    out << r.id << ',' << r.map << ',' << r.variant << ',' << r.seed << ',' << r.status << ','
        << r.exit_code << ",\"" << error << '"';
    for (const std::string& m : metrics) {
      double v = kNaN;
      for (const auto& [name, value] : r.metrics)
        if (name == m) v = value;
      out << ',' << number(v);
    }
    out << '\n';
  }
  return out.str();
}

std::string summaryCsv(const ReportTables& t) {
  std::ostringstream out;
  out << "metric,map,variant,n,mean,sd,ci95_low,ci95_high\n";
  for (const Cell& c : t.cells())
    out << c.metric << ',' << c.map << ',' << c.variant << ',' << c.stats.n << ','
        << number(c.stats.mean) << ',' << number(c.stats.sd) << ',' << number(c.stats.ci_low) << ','
        << number(c.stats.ci_high) << '\n';
  return out.str();
}

std::string pairedCsv(const ReportTables& t) {
  std::ostringstream out;
  out << "metric,map,variant,baseline,pairs,mean_difference,sd,ci95_low,ci95_high\n";
  for (const Cell& c : t.cells())
    if (c.has_pair)
      out << c.metric << ',' << c.map << ',' << c.variant << ',' << t.baseline() << ','
          << c.paired.n << ',' << number(c.paired.mean) << ',' << number(c.paired.sd) << ','
          << number(c.paired.ci_low) << ',' << number(c.paired.ci_high) << '\n';
  return out.str();
}

std::string interval(const SampleStatistics& s) {
  if (!std::isfinite(s.ci_low)) return "-";
  return "[" + number(s.ci_low) + ", " + number(s.ci_high) + "]";
}

void markdownCounts(std::ostream& out, const ReportRuns& runs, const std::string& baseline) {
  std::map<std::string, int> counts;
  for (const ReportRun& r : runs.runs) ++counts[r.status];
  out << "# marblebot report\n\n" << runs.runs.size() << " runs:";
  for (const auto& [status, n] : counts) out << ' ' << n << ' ' << status << ';';
  out << " variants:";
  for (const std::string& v : runs.variants) out << ' ' << v;
  out << ". Mean, sample standard deviation and 95% Student t interval over seeds; paired "
         "differences from `"
      << baseline << "` over the (map, seed) pairs both variants made.\n\n";
  if (counts["ok"] == static_cast<int>(runs.runs.size())) return;
  out << "## Runs not made\n\n| run | status | exit code | error |\n| --- | --- | --- | --- |\n";
  for (const ReportRun& r : runs.runs)
    if (r.status != "ok")
      out << "| " << r.id << " | " << r.status << " | " << r.exit_code << " | " << r.error
          << " |\n";
  out << '\n';
}

std::string markdown(const ReportRuns& runs, const ReportTables& t) {
  std::ostringstream out;
  markdownCounts(out, runs, t.baseline());
  for (const std::string& metric : t.metrics()) {
    out << "## " << metric << "\n\n| map | variant | n | mean | sd | 95% CI | "
        << "difference from " << t.baseline() << " (pairs) | 95% CI |\n"
        << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const Cell& c : t.cells()) {
      if (c.metric != metric) continue;
      out << "| " << c.map << " | " << c.variant << " | " << c.stats.n << " | "
          << number(c.stats.mean) << " | " << number(c.stats.sd) << " | " << interval(c.stats)
          << " | ";
      if (c.has_pair)
        out << number(c.paired.mean) << " (" << c.paired.n << ") | " << interval(c.paired)
            << " |\n";
      else
        out << "- | - |\n";
    }
    out << '\n';
  }
  return out.str();
}

void writeChart(const ReportTables& t, const std::string& metric, const std::string& runs_text,
                const OutputDirectory& out, const std::string& file) {
  BarChart chart;
  chart.title = metric + " (" + runs_text + ")";
  chart.y_label = "mean, 95% CI over seeds";
  chart.categories = t.groups();
  std::map<std::string, std::size_t> series_of;
  for (const Cell& c : t.cells()) {
    if (c.metric != metric) continue;
    if (!series_of.count(c.variant)) {
      series_of[c.variant] = chart.series.size();
      chart.series.push_back({c.variant, {}});
      chart.error_bars.emplace_back();
    }
    chart.series[series_of[c.variant]].values.push_back(c.stats.mean);
    chart.error_bars[series_of[c.variant]].emplace_back(c.stats.ci_low, c.stats.ci_high);
  }
  writeBarChartPng(chart, out.temporaryPath(file));
  out.commit(file);
}

}  // namespace

std::vector<std::string> writeSweepReport(const ReportRuns& runs, const std::string& baseline,
                                          const OutputDirectory& out) {
  if (runs.runs.empty()) throw InputError(out.path() + ": no runs found to report on");
  const std::string base = baseline.empty() ? runs.variants.front() : baseline;
  if (std::find(runs.variants.begin(), runs.variants.end(), base) == runs.variants.end())
    throw InputError("--baseline " + base + ": no such variant among the runs");
  const ReportTables tables(runs, base);
  std::vector<std::string> files{"report.md", "report_runs.csv", "report_summary.csv",
                                 "report_paired.csv"};
  out.writeText("report_runs.csv", runsCsv(runs, tables.metrics()));
  out.writeText("report_summary.csv", summaryCsv(tables));
  out.writeText("report_paired.csv", pairedCsv(tables));
  const std::string runs_text = std::to_string(runs.runs.size()) + " runs";
  for (const std::string& metric : tables.metrics()) {
    files.push_back("report_" + metric + ".png");
    writeChart(tables, metric, runs_text, out, files.back());
  }
  out.writeText("report.md", markdown(runs, tables));
  return files;
}

}  // namespace marblebot::eval
