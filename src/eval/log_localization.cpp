#include "marblebot/eval/log_localization.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/eval/metrics.h"
#include "marblebot/report/run_report.h"

namespace marblebot::eval {

std::vector<TimedPose> readTumTrajectory(std::istream& in, const std::string& source) {
  std::vector<TimedPose> poses;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& value : v) {
      std::string token;
      const auto where = source + ":" + std::to_string(number);
      if (!(fields >> token)) throw InputError(where + ": expected timestamp tx ty tz qx qy qz qw");
      const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (error != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value))
        throw InputError(where + ": '" + token + "' is not a finite number");
    }
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    poses.push_back({v[0], {v[1], v[2], yaw}});
  }
  return poses;
}

std::vector<std::optional<Pose2>> referencePoses(const std::vector<CarmenScanRecord>& records,
                                                 const std::vector<TimedPose>& tum,
                                                 double tolerance_s) {
  std::vector<TimedPose> sorted = tum;
  std::sort(sorted.begin(), sorted.end(),
            [](const TimedPose& a, const TimedPose& b) { return a.t_s < b.t_s; });
  std::vector<std::optional<Pose2>> out;
  for (const CarmenScanRecord& r : records) {
    if (r.truth) {
      out.push_back(r.truth);
      continue;
    }
    const double t = r.scan.stamp_s;
    const auto after = std::lower_bound(sorted.begin(), sorted.end(), t,
                                        [](const TimedPose& p, double s) { return p.t_s < s; });
    std::optional<Pose2> best;
    double best_dt = tolerance_s;
    for (auto it : {after, after == sorted.begin() ? sorted.end() : after - 1}) {
      if (it == sorted.end()) continue;
      const double dt = std::abs(it->t_s - t);
      if (dt <= best_dt) best_dt = dt, best = it->pose;
    }
    out.push_back(best);
  }
  return out;
}

LogErrors logErrors(const LogReplay& replay, const std::vector<std::optional<Pose2>>& reference) {
  std::vector<double> position, heading;
  for (std::size_t i = 0; i < replay.steps.size() && i < reference.size(); ++i) {
    if (!reference[i]) continue;
    const Pose2& e = replay.steps[i].estimate;
    position.push_back(std::hypot(e.x - reference[i]->x, e.y - reference[i]->y));
    heading.push_back(radToDeg(std::abs(angleDifference(e.theta, reference[i]->theta))));
  }
  LogErrors errors;
  errors.matched = static_cast<int>(position.size());
  if (position.empty()) return errors;
  errors.rmse_m = rms(position);
  errors.p95_m = percentile(position, 0.95);
  errors.max_m = *std::max_element(position.begin(), position.end());
  errors.heading_rmse_deg = rms(heading);
  return errors;
}

std::vector<std::string> localizeOutputFiles() {
  return {"summary.json", "estimate.tum", "localize.png"};
}

namespace {

std::vector<TrajectorySample> samplesOf(const LocalizeReport& report) {
  std::vector<TrajectorySample> samples;
  for (std::size_t i = 0; i < report.replay->steps.size(); ++i) {
    const LogReplayStep& step = report.replay->steps[i];
    TrajectorySample s;
    s.t_s = step.t_s;
    s.estimate = step.estimate;
    const auto& reference = (*report.reference_poses)[i];
    s.truth = reference ? *reference : step.estimate;  // no reference: the estimate alone
    samples.push_back(s);
  }
  return samples;
}

std::string summaryJsonText(const LocalizeReport& report) {
  nlohmann::ordered_json j;
  j["log"] = report.log;
  j["map"] = report.map;
  j["seed"] = report.seed;
  j["start"] = report.global ? "global" : "initial pose";
  j["scans"] = report.replay->steps.size();
  j["updates"] = report.replay->summary.updates;
  j["final_status"] =
      report.replay->steps.empty() ? "none" : toString(report.replay->steps.back().status);
  if (!report.replay->steps.empty()) {
    const Pose2& e = report.replay->steps.back().estimate;
    j["final_estimate"] = {e.x, e.y, e.theta};
  }
  if (report.errors) {
    const LogErrors& e = *report.errors;
    j["reference"] = report.reference.empty() ? "TRUEPOS lines of the log" : report.reference;
    j["error"] = {{"matched_scans", e.matched},
                  {"rmse_m", e.rmse_m},
                  {"p95_m", e.p95_m},
                  {"max_m", e.max_m},
                  {"heading_rmse_deg", e.heading_rmse_deg}};
  }
  return j.dump(2) + "\n";
}

}  // namespace

void writeLocalizeOutputs(const LocalizeReport& report, const OccupancyGrid& grid, int max_px,
                          const OutputDirectory& out) {
  const std::vector<TrajectorySample> samples = samplesOf(report);
  std::string tum = tumHeader(true);
  for (const TrajectorySample& s : samples) tum += tumRow(s, true);
  out.writeText("estimate.tum", tum);
  const std::vector<MarbleRecord> no_marbles;
  const std::vector<Point2> no_collisions;
  OverviewContent content;
  content.grid = &grid;
  content.trajectory = &samples;
  content.marbles = &no_marbles;
  content.collisions = &no_collisions;
  content.title = "localize " + report.log + ": " + localizeSummaryLine(report);
  writeOverviewPng(content, max_px, out.file("localize.png"));
  out.writeText("summary.json", summaryJsonText(report));
}

std::string localizeSummaryLine(const LocalizeReport& report) {
  std::ostringstream line;
  line.precision(3);
  line << report.replay->steps.size() << " scans, " << report.replay->summary.updates
       << " filter updates";
  if (report.errors && report.errors->matched > 0)
    line << ", error against the reference (" << report.errors->matched << " scans): RMSE "
         << report.errors->rmse_m << " m, p95 " << report.errors->p95_m << " m, heading RMSE "
         << report.errors->heading_rmse_deg << " deg";
  return line.str();
}

}  // namespace marblebot::eval
