// localization.json: one localization case run, written by the run and read back by the eval
// and the report. Doubles are written exactly (nlohmann's shortest round trip), so tables and
// plots made from the file are the same as made from the run in memory.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "marblebot/core/error.h"
#include "marblebot/eval/localization_experiment.h"

namespace marblebot::eval {
namespace {

using Json = nlohmann::ordered_json;

// JSON has no NaN: null stands for it.
Json numberOrNull(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

double numberOf(const Json& value) {
  return value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>();
}

Json filterJson(const LocalizationSummary& f) {
  return {{"updates", f.updates},
          {"resamples", f.resamples},
          {"recoveries", f.recoveries},
          {"injected_particles", f.injected_particles},
          {"relocalizations", f.relocalizations},
          {"weight_collapses", f.weight_collapses},
          {"particles_min", f.particles_min},
          {"particles_max", f.particles_max},
          {"particles_mean", numberOrNull(f.particles_mean)}};
}

LocalizationSummary filterOf(const Json& j) {
  LocalizationSummary f;
  f.updates = j.at("updates").get<std::uint64_t>();
  f.resamples = j.at("resamples").get<std::uint64_t>();
  f.recoveries = j.at("recoveries").get<std::uint64_t>();
  f.injected_particles = j.at("injected_particles").get<std::uint64_t>();
  f.relocalizations = j.at("relocalizations").get<std::uint64_t>();
  f.weight_collapses = j.at("weight_collapses").get<std::uint64_t>();
  f.particles_min = j.at("particles_min").get<std::size_t>();
  f.particles_max = j.at("particles_max").get<std::size_t>();
  f.particles_mean = numberOf(j.at("particles_mean"));
  return f;
}

Json seriesJson(const std::vector<ErrorSample>& series) {
  Json t = Json::array(), pf = Json::array(), heading = Json::array(), odom = Json::array(),
       inliers = Json::array();
  for (const ErrorSample& e : series) {
    t.push_back(numberOrNull(e.t_s));
    pf.push_back(numberOrNull(e.pf_m));
    heading.push_back(numberOrNull(e.pf_heading_deg));
    odom.push_back(numberOrNull(e.odom_m));
    inliers.push_back(numberOrNull(e.pf_inlier_fraction));
  }
  return {{"t_s", t},
          {"pf_error_m", pf},
          {"pf_heading_error_deg", heading},
          {"odom_error_m", odom},
          {"pf_inlier_fraction", inliers}};
}

std::vector<ErrorSample> seriesOf(const Json& j) {
  std::vector<ErrorSample> series(j.at("t_s").size());
  for (std::size_t i = 0; i < series.size(); ++i)
    series[i] = {numberOf(j.at("t_s").at(i)), numberOf(j.at("pf_error_m").at(i)),
                 numberOf(j.at("pf_heading_error_deg").at(i)), numberOf(j.at("odom_error_m").at(i)),
                 numberOf(j.at("pf_inlier_fraction").at(i))};
  return series;
}

}  // namespace

std::string localizationRunJson(const LocalizationRun& r) {
  Json j;
  j["case"] = r.case_name;
  j["seed"] = r.seed;
  j["sim_s"] = r.sim_s;
  j["pf_rmse_m"] = numberOrNull(r.pf_rmse_m);
  j["pf_p95_m"] = numberOrNull(r.pf_p95_m);
  j["pf_max_m"] = numberOrNull(r.pf_max_m);
  j["pf_heading_rmse_deg"] = numberOrNull(r.pf_heading_rmse_deg);
  j["odom_rmse_m"] = numberOrNull(r.odom_rmse_m);
  j["odom_final_m"] = numberOrNull(r.odom_final_m);
  j["converged_s"] = r.converged_s;
  j["filter"] = filterJson(r.filter);
  j["series"] = seriesJson(r.series);
  Json hourly = Json::array();
  for (double mb : r.rss_hourly_mb) hourly.push_back(mb);
  j["profile"] = {{"rss_start_mb", r.rss_start_mb},
                  {"rss_end_mb", r.rss_end_mb},
                  {"rss_hourly_mb", hourly},
                  {"update_time_mean_s", r.filter.update_time_mean_s},
                  {"update_time_max_s", r.filter.update_time_max_s}};
  return j.dump(1) + "\n";
}

LocalizationRun parseLocalizationRunJson(const std::string& text, const std::string& source) {
  try {
    const Json j = Json::parse(text);
    LocalizationRun r;
    r.case_name = j.at("case").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.sim_s = j.at("sim_s").get<double>();
    r.pf_rmse_m = numberOf(j.at("pf_rmse_m"));
    r.pf_p95_m = numberOf(j.at("pf_p95_m"));
    r.pf_max_m = numberOf(j.at("pf_max_m"));
    r.pf_heading_rmse_deg = numberOf(j.at("pf_heading_rmse_deg"));
    r.odom_rmse_m = numberOf(j.at("odom_rmse_m"));
    r.odom_final_m = numberOf(j.at("odom_final_m"));
    r.converged_s = j.at("converged_s").get<double>();
    r.filter = filterOf(j.at("filter"));
    r.series = seriesOf(j.at("series"));
    const Json& p = j.at("profile");
    r.rss_start_mb = p.at("rss_start_mb").get<double>();
    r.rss_end_mb = p.at("rss_end_mb").get<double>();
    r.rss_hourly_mb = p.at("rss_hourly_mb").get<std::vector<double>>();
    r.filter.update_time_mean_s = p.at("update_time_mean_s").get<double>();
    r.filter.update_time_max_s = p.at("update_time_max_s").get<double>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not a localization case record (" + e.what() + ")");
  }
}

}  // namespace marblebot::eval
