#include "marblebot/report/run_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

// JSON has no NaN or infinity: report them (and "not measured" values) as null.
nlohmann::json numberOrNull(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

// Fixed, locale-free formatting with enough digits for mm and mrad.
std::string fixed(double value, int digits) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// The summary's world section: its numbers, then the closed doors when there are any.
nlohmann::ordered_json worldJson(const RunSummary& s) {
  nlohmann::ordered_json world = nlohmann::ordered_json::object();
  for (const auto& [name, value] : s.world) world[name] = value;
  if (s.closed_doors.empty()) return world;
  nlohmann::ordered_json doors = nlohmann::ordered_json::array();
  for (const RunSummary::ClosedDoorRecord& d : s.closed_doors)
    doors.push_back({{"x", d.middle.x},
                     {"y", d.middle.y},
                     {"found", d.found},
                     {"seen_scans", d.seen_scans},
                     {"seen_from_m", d.seen_from_m},
                     {"reachable", d.reachable},
                     {"skipped_node_m", d.skipped_node_m},
                     {"handled", d.handled()}});
  world["closed_doors"] = doors;
  return world;
}

}  // namespace

void LocalizationErrorAccumulator::add(const Pose2& truth, const Pose2& estimate) {
  const double e = distance(truth, estimate);
  const double h = angleDifference(truth.theta, estimate.theta);
  sum_sq_position_ += e * e;
  sum_sq_heading_ += h * h;
  max_error_ = std::max(max_error_, e);
  ++samples_;
}

LocalizationStats LocalizationErrorAccumulator::stats() const {
  if (samples_ == 0) return {};
  const double n = static_cast<double>(samples_);
  return {std::sqrt(sum_sq_position_ / n), max_error_, radToDeg(std::sqrt(sum_sq_heading_ / n)),
          samples_};
}

std::string summaryJson(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["version"] = s.version;
  j["seed"] = s.seed;
  j["map"] = s.map;
  j["command"] = s.command;
  j["sim_time_s"] = s.sim_time_s;
  j["time_limit_s"] = s.time_limit_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = numberOrNull(s.real_time_factor);
  j["ticks"] = s.ticks;
  j["collisions"] = s.collisions;
  j["distance_m"] = s.distance_m;
  j["completed"] = s.completed;
  j["exit_reason"] = s.exit_reason;
  j["start"] = {s.start.x, s.start.y, s.start.theta};
  nlohmann::ordered_json modules = nlohmann::ordered_json::object();
  for (const auto& [name, mode] : s.modules) modules[name] = mode;
  j["modules"] = modules;
  j["rooms"] = {{"total", s.rooms_total}, {"visited", s.rooms_visited}};
  if (s.rooms_passed > 0) j["rooms"]["passed"] = s.rooms_passed;
  j["marbles"] = {{"total", s.marbles_total},
                  {"mapped", s.marbles_mapped},
                  {"mapped_within_0_3m", s.marbles_mapped_within_0_3m},
                  {"false_mapped",
                   s.marbles_false < 0 ? nlohmann::json(nullptr) : nlohmann::json(s.marbles_false)},
                  {"collected", s.marbles_collected},
                  {"position_error_m", s.marble_position_error_m < 0
                                           ? nlohmann::json(nullptr)
                                           : numberOrNull(s.marble_position_error_m)}};
  if (!s.false_marbles.empty()) {
    nlohmann::ordered_json falses = nlohmann::ordered_json::array();
    for (const RunSummary::FalseMarbleRecord& f : s.false_marbles)
      falses.push_back({{"x", f.at.x}, {"y", f.at.y}, {"near", f.near}, {"near_m", f.near_m}});
    j["marbles"]["false"] = falses;
  }
  j["localization"] = {{"mode", s.localization_mode},
                       {"rmse_m", numberOrNull(s.localization.rmse_m)},
                       {"max_error_m", numberOrNull(s.localization.max_error_m)},
                       {"heading_rmse_deg", numberOrNull(s.localization.heading_rmse_deg)},
                       {"samples", s.localization.samples},
                       {"odometry_final_error_m", numberOrNull(s.odometry_final_error_m)}};
  if (!s.localization_status.empty()) j["localization"]["status"] = s.localization_status;
  for (const auto& [name, value] : s.localization_filter)
    j["localization"]["filter"][name] = numberOrNull(value);
  nlohmann::ordered_json collisions = nlohmann::ordered_json::array();
  for (const auto& [t, p] : s.collision_log)
    collisions.push_back({{"t_s", t}, {"x", p.x}, {"y", p.y}});
  j["collision_log"] = collisions;
  j["world"] = worldJson(s);
  if (s.has_mission) {
    nlohmann::ordered_json mission = nlohmann::ordered_json::object();
    mission["route"] = s.route;
    mission["phase"] = s.mission_phase;
    for (const auto& [name, value] : s.mission) mission[name] = value;
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const auto& [t, text] : s.events) events.push_back({{"t_s", t}, {"event", text}});
    mission["events"] = events;
    j["mission"] = mission;
    nlohmann::ordered_json efficiency = nlohmann::ordered_json::object();
    for (const auto& [name, value] : s.efficiency) efficiency[name] = numberOrNull(value);
    j["efficiency"] = efficiency;
  }
  nlohmann::ordered_json profile = nlohmann::ordered_json::object();
  for (const auto& [phase, seconds] : s.profile) profile[phase] = seconds;
  j["profile"] = profile;
  return j.dump(2) + "\n";
}

const char* const kTrajectoryCsvHeader =
    "t,x,y,theta,est_x,est_y,est_theta,odom_x,odom_y,odom_theta,v,omega\n";

std::string trajectoryCsvRow(const TrajectorySample& s) {
  std::string row = fixed(s.t_s, 3);
  for (const Pose2* p : {&s.truth, &s.estimate, &s.odometry})
    row += ',' + fixed(p->x, 5) + ',' + fixed(p->y, 5) + ',' + fixed(p->theta, 6);
  row += ',' + fixed(s.speed_m_s, 5) + ',' + fixed(s.turn_rate_rad_s, 6) + '\n';
  return row;
}

namespace {

double numberOr(const nlohmann::json& j, const char* key, double missing) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : missing;
}

void parseMarbles(const nlohmann::json& m, RunSummary& s) {
  s.marbles_total = m.at("total").get<int>();
  s.marbles_mapped = m.at("mapped").get<int>();
  s.marbles_mapped_within_0_3m = m.at("mapped_within_0_3m").get<int>();
  s.marbles_false = static_cast<int>(numberOr(m, "false_mapped", -1));
  s.marbles_collected = m.at("collected").get<int>();
  s.marble_position_error_m = numberOr(m, "position_error_m", -1.0);
}

// The value of figure `name` in a summary's (name, value) section; NaN when absent.
double figureNamed(const std::vector<std::pair<std::string, double>>& figures,
                   const std::string& name) {
  for (const auto& [figure, value] : figures)
    if (figure == name) return value;
  return NAN;
}

}  // namespace

double efficiencyFigure(const RunSummary& summary, const std::string& name) {
  return figureNamed(summary.efficiency, name);
}

double worldFigure(const RunSummary& summary, const std::string& name) {
  return figureNamed(summary.world, name);
}

RunSummary parseSummaryJson(const std::string& text, const std::string& source) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    RunSummary s;
    s.version = j.at("version").get<std::string>();
    s.seed = j.at("seed").get<std::uint64_t>();
    s.map = j.at("map").get<std::string>();
    s.command = j.value("command", std::vector<std::string>{});
    s.sim_time_s = j.at("sim_time_s").get<double>();
    s.time_limit_s = numberOr(j, "time_limit_s", 0.0);
    s.wall_time_s = j.at("wall_time_s").get<double>();
    s.real_time_factor = numberOr(j, "real_time_factor", 0.0);
    s.ticks = j.at("ticks").get<std::uint64_t>();
    s.collisions = j.at("collisions").get<int>();
    s.distance_m = j.at("distance_m").get<double>();
    s.completed = j.at("completed").get<bool>();
    s.exit_reason = j.at("exit_reason").get<std::string>();
    s.rooms_total = j.at("rooms").at("total").get<int>();
    s.rooms_visited = j.at("rooms").at("visited").get<int>();
    s.rooms_passed = static_cast<int>(numberOr(j.at("rooms"), "passed", 0));
    parseMarbles(j.at("marbles"), s);
    const nlohmann::json& l = j.at("localization");
    s.localization_mode = l.at("mode").get<std::string>();
    s.localization.rmse_m = numberOr(l, "rmse_m", NAN);
    s.localization.max_error_m = numberOr(l, "max_error_m", NAN);
    s.localization.heading_rmse_deg = numberOr(l, "heading_rmse_deg", NAN);
    s.localization.samples = l.at("samples").get<std::uint64_t>();
    s.has_mission = j.contains("mission");
    if (j.contains("efficiency"))
      for (const auto& [name, value] : j.at("efficiency").items())
        s.efficiency.emplace_back(name, value.is_number() ? value.get<double>() : NAN);
    if (j.contains("world"))  // the numbers only (closed_doors is a list)
      for (const auto& [name, value] : j.at("world").items())
        if (value.is_number()) s.world.emplace_back(name, value.get<double>());
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not a run summary (" + e.what() + ")");
  }
}

std::string trajectoryCsv(const std::vector<TrajectorySample>& samples) {
  std::string out = kTrajectoryCsvHeader;
  for (const auto& s : samples) out += trajectoryCsvRow(s);
  return out;
}

std::string tumHeader(bool estimate) {
  return std::string("# timestamp tx ty tz qx qy qz qw (") +
         (estimate ? "robot estimate" : "ground truth") + ", world frame, s and m)\n";
}

std::string tumRow(const TrajectorySample& s, bool estimate) {
  const Pose2& p = estimate ? s.estimate : s.truth;
  // Rotation about z by theta as a unit quaternion.
  return fixed(s.t_s, 3) + ' ' + fixed(p.x, 5) + ' ' + fixed(p.y, 5) + " 0 0 0 " +
         fixed(std::sin(p.theta / 2), 7) + ' ' + fixed(std::cos(p.theta / 2), 7) + '\n';
}

std::string tumTrajectory(const std::vector<TrajectorySample>& samples, bool estimate) {
  std::string out = tumHeader(estimate);
  for (const auto& s : samples) out += tumRow(s, estimate);
  return out;
}

TrajectoryFiles::TrajectoryFiles(const std::string& csv_path, const std::string& truth_tum_path,
                                 const std::string& estimate_tum_path) {
  const auto open = [](File& file, const std::string& path, const std::string& header) {
    if (path.empty()) return;
    file.path = path;
    file.out.open(path, std::ios::binary | std::ios::trunc);
    file.out << header;
    if (!file.out) throw RunError(path + ": cannot be written");
  };
  open(csv_, csv_path, kTrajectoryCsvHeader);
  open(truth_tum_, truth_tum_path, tumHeader(false));
  open(estimate_tum_, estimate_tum_path, tumHeader(true));
}

void TrajectoryFiles::add(const TrajectorySample& sample) {
  csv_.out << trajectoryCsvRow(sample);
  if (truth_tum_.out.is_open()) truth_tum_.out << tumRow(sample, false);
  if (estimate_tum_.out.is_open()) estimate_tum_.out << tumRow(sample, true);
}

void TrajectoryFiles::close() {
  for (File* file : {&csv_, &truth_tum_, &estimate_tum_}) {
    if (!file->out.is_open()) continue;
    file->out.close();
    if (!file->out) throw RunError(file->path + ": write failed (disk full?)");
  }
}

std::string marblesCsv(const std::vector<MarbleRecord>& marbles) {
  std::ostringstream out;
  out << "id,x,y,collected,collected_at_s,mapped,mapped_x,mapped_y,error_m\n";
  for (const auto& m : marbles) {
    out << m.id << ',' << fixed(m.truth.x, 4) << ',' << fixed(m.truth.y, 4) << ','
        << (m.collected ? 1 : 0) << ',' << (m.collected ? fixed(m.collected_at_s, 2) : "") << ','
        << (m.mapped ? 1 : 0) << ',';
    if (m.mapped)
      out << fixed(m.mapped_position.x, 4) << ',' << fixed(m.mapped_position.y, 4) << ','
          << fixed(m.error_m, 4);
    else
      out << ",,";
    out << '\n';
  }
  return out.str();
}

std::vector<int> matchMappedMarbles(std::vector<MarbleRecord>& marbles,
                                    const std::vector<Point2>& mapped, double gate_m) {
  struct Pair {
    double d;
    int mapped, truth;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < mapped.size(); ++i)
    for (std::size_t j = 0; j < marbles.size(); ++j) {
      const double d = distance(mapped[i], marbles[j].truth);
      if (d <= gate_m) pairs.push_back({d, static_cast<int>(i), static_cast<int>(j)});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d != b.d ? a.d < b.d : a.mapped != b.mapped ? a.mapped < b.mapped : a.truth < b.truth;
  });
  std::vector<bool> used(mapped.size(), false);
  for (const Pair& p : pairs) {
    MarbleRecord& m = marbles[p.truth];
    if (used[p.mapped] || m.mapped) continue;
    used[p.mapped] = true;
    m.mapped = true;
    m.mapped_position = mapped[p.mapped];
    m.error_m = p.d;
  }
  std::vector<int> unmatched;
  for (std::size_t i = 0; i < mapped.size(); ++i)
    if (!used[i]) unmatched.push_back(static_cast<int>(i));
  return unmatched;
}

}  // namespace marblebot
