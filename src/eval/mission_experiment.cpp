#include "marblebot/eval/mission_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/eval/statistics.h"
#include "marblebot/report/charts.h"

namespace marblebot::eval {
namespace {

std::string fmt(double value, int digits = 3) {
  if (!std::isfinite(value)) return "";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

}  // namespace

const std::vector<MissionVariant>& knownMissionVariants() {
  const auto set = [](std::initializer_list<const char*> assignments) {
    std::vector<std::string> args;
    for (const char* a : assignments) args.insert(args.end(), {"--set", a});
    return args;
  };
  // Issue #18's strategy changes all on (each alone is a variant of its own), camera frames 3
  // a second while driving (more of the way covered, fewer nodes to drive to), and the three
  // keys that keep the faster mission off the walls: paths that keep the wide clearance where
  // the map allows, turns on the spot left to the follower, and avoidance for a return about
  // to touch the hull (README, "Efficiency").
  const std::vector<std::string> issue18 =
      set({"mission.view_turns=true", "mission.skip_seen_nodes=true",
           "mission.fetch_on_the_way=true", "mission.look_turn_rate_rad_s=1.6",
           "mission.frame_rate_turning_hz=5", "mission.frame_rate_driving_hz=3",
           "mission.fetch_min_observations_at_end=1", "mission.clearance_cost_weight=2",
           "mission.avoidance_on_spot_turns=false", "mission.avoidance_contact_margin_m=0.03"});
  std::vector<std::string> issue18_known = issue18;
  issue18_known.insert(issue18_known.end(), {"--set", "mission.marbles_known=true"});
  static const std::vector<MissionVariant> kVariants = {
      {"all-on", {}},
      {"localization-odom", {"--localization", "odom"}},
      {"localization-truth", {"--localization", "truth"}},
      {"route-greedy", {"--route", "greedy"}},
      {"route-qlearn", {"--route", "qlearn"}},
      {"planner-straight", {"--planner", "straight"}},
      {"avoidance-off", {"--avoidance", "off"}},
      {"vision-off", {"--vision", "off"}},
      {"collect-off", {"--collect", "off"}},
      {"marbles-known", set({"mission.marbles_known=true"})},
      {"view-turns", set({"mission.view_turns=true"})},
      {"skip-seen-nodes", set({"mission.skip_seen_nodes=true"})},
      {"fetch-on-the-way", set({"mission.fetch_on_the_way=true"})},
      {"fast-look-turns",
       set({"mission.look_turn_rate_rad_s=1.6", "mission.frame_rate_turning_hz=5"})},
      {"fetch-once-seen", set({"mission.fetch_min_observations_at_end=1"})},
      {"issue-18", issue18},
      {"issue-18-known", issue18_known},
  };
  return kVariants;
}

std::vector<MissionVariant> chooseMissionVariants(const std::vector<std::string>& names) {
  if (names.size() == 1 && names[0] == "all") return knownMissionVariants();
  std::vector<MissionVariant> chosen;
  for (const std::string& name : names) {
    bool found = false;
    for (const MissionVariant& v : knownMissionVariants())
      if (v.name == name) chosen.push_back(v), found = true;
    if (!found) {
      std::string known;
      for (const MissionVariant& v : knownMissionVariants())
        known += (known.empty() ? "" : ", ") + v.name;
      throw InputError("--variants '" + name + "': expected all or any of " + known);
    }
  }
  return chosen;
}

void MissionExperimentOptions::validate() const {
  if (runs < 1 || runs > 1000)
    throw InputError("--runs " + std::to_string(runs) + ": expected 1 to 1000");
}

void MissionAggregate::add(const RunSummary& s) {
  ++runs;
  completed += s.completed;
  mission_complete += s.exit_reason == "mission_complete";
  collisions += s.collisions;
  runs_with_collision += s.collisions > 0;
  marbles += s.marbles_total;
  mapped_03 += s.marbles_mapped_within_0_3m;
  collected += s.marbles_collected;
  if (s.marble_position_error_m >= 0) error_sum += s.marble_position_error_m, ++error_runs;
  distance += s.distance_m;
  sim_time += s.sim_time_s;
  wall_time += s.wall_time_s;
  max_sim_time = std::max(max_sim_time, s.sim_time_s);
  sim_times.push_back(s.sim_time_s);
  distance_over_oracle.push_back(efficiencyFigure(s, "distance_over_oracle"));
  time_over_oracle.push_back(efficiencyFigure(s, "time_over_oracle"));
  spl.push_back(efficiencyFigure(s, "spl"));
  last_marble_s.push_back(efficiencyFigure(s, "last_marble_s"));
  // The realistic world's closed doors (none in the clean world: the figures are NaN there).
  const double doors = worldFigure(s, "realistic_closed_doors");
  if (std::isfinite(doors)) {
    closed_doors += static_cast<int>(doors);
    closed_doors_seen += static_cast<int>(worldFigure(s, "realistic_closed_doors_seen"));
    closed_doors_found += static_cast<int>(worldFigure(s, "realistic_closed_doors_found"));
    closed_doors_reachable += static_cast<int>(worldFigure(s, "realistic_closed_doors_reachable"));
    closed_doors_handled += static_cast<int>(worldFigure(s, "realistic_closed_doors_handled"));
  }
}

std::string missionRunsCsv(const std::vector<MissionRunRow>& runs) {
  std::ostringstream out;
  out << "map,variant,seed,completed,exit_reason,sim_time_s,wall_time_s,real_time_factor,"
         "collisions,distance_m,rooms_total,rooms_visited,marbles_total,marbles_mapped,"
         "marbles_mapped_within_0_3m,marbles_false,marbles_collected,position_error_m,"
         "localization_rmse_m,oracle_tour_m,oracle_time_s,distance_over_oracle,"
         "time_over_oracle,spl,first_marble_s,median_marble_s,last_marble_s,closed_doors,"
         "closed_doors_seen,closed_doors_found,closed_doors_reachable,closed_doors_handled\n";
  for (const MissionRunRow& r : runs) {
    const RunSummary& s = r.summary;
    out << r.map << ',' << r.variant << ',' << r.seed << ',' << (s.completed ? 1 : 0) << ','
        << s.exit_reason << ',' << fmt(s.sim_time_s, 2) << ',' << fmt(s.wall_time_s, 3) << ','
        << fmt(s.real_time_factor, 1) << ',' << s.collisions << ',' << fmt(s.distance_m, 2) << ','
        << s.rooms_total << ',' << s.rooms_visited << ',' << s.marbles_total << ','
        << s.marbles_mapped << ',' << s.marbles_mapped_within_0_3m << ','
        << (s.marbles_false < 0 ? "" : std::to_string(s.marbles_false)) << ','
        << s.marbles_collected << ','
        << (s.marble_position_error_m < 0 ? "" : fmt(s.marble_position_error_m, 4)) << ','
        << fmt(s.localization.rmse_m, 4);
    for (const char* figure :
         {"oracle_tour_m", "oracle_time_s", "distance_over_oracle", "time_over_oracle", "spl",
          "first_marble_s", "median_marble_s", "last_marble_s"})
      out << ',' << fmt(efficiencyFigure(s, figure), 3);
    for (const char* figure :
         {"realistic_closed_doors", "realistic_closed_doors_seen", "realistic_closed_doors_found",
          "realistic_closed_doors_reachable", "realistic_closed_doors_handled"})
      out << ',' << fmt(worldFigure(s, figure), 0);
    out << '\n';
  }
  return out.str();
}

std::string missionTableText(const std::vector<MissionAggregate>& table) {
  std::string text =
      "map        variant              runs  done  mapped<=0.3m  collected  err_m  "
      "collisions  distance_m  sim_s(max)  median_s  d/oracle  t/oracle   spl      rtf\n";
  for (const MissionAggregate& g : table) {
    char line[320];
    std::snprintf(
        line, sizeof line,
        "%-10s %-20s %4d  %4d  %11.1f%%  %8.1f%%  %5s  %10d  %10.0f  %5.0f(%4.0f)  %8.0f  %8s  "
        "%8s  %5s  %7.0f\n",
        g.map.c_str(), g.variant.c_str(), g.runs, g.mission_complete,
        100 * g.mapped_03 / std::max(1.0, g.marbles), 100 * g.collected / std::max(1.0, g.marbles),
        g.error_runs ? fmt(g.error_sum / g.error_runs, 3).c_str() : "-", g.collisions,
        g.distance / g.runs, g.sim_time / g.runs, g.max_sim_time, median(g.sim_times),
        fmt(median(g.distance_over_oracle), 2).c_str(), fmt(median(g.time_over_oracle), 2).c_str(),
        fmt(median(g.spl), 2).c_str(), g.wall_time > 0 ? g.sim_time / g.wall_time : 0.0);
    text += line;
  }
  return text;
}

std::string missionSummaryCsv(const std::vector<MissionAggregate>& table) {
  std::ostringstream out;
  out << "map,variant,runs,completed,mission_complete,marbles,mapped_within_0_3m_share,"
         "collected_share,position_error_m,collisions,runs_with_collision,distance_m_mean,"
         "sim_time_s_mean,sim_time_s_max,real_time_factor,sim_time_s_median,"
         "distance_over_oracle_median,time_over_oracle_median,spl_median,last_marble_s_median,"
         "closed_doors,closed_doors_seen,closed_doors_found,closed_doors_reachable,"
         "closed_doors_handled\n";
  for (const MissionAggregate& g : table)
    out << g.map << ',' << g.variant << ',' << g.runs << ',' << g.completed << ','
        << g.mission_complete << ',' << g.marbles << ',' << fmt(g.mapped_03 / g.marbles, 4) << ','
        << fmt(g.collected / g.marbles, 4) << ','
        << (g.error_runs ? fmt(g.error_sum / g.error_runs, 4) : "") << ',' << g.collisions << ','
        << g.runs_with_collision << ',' << fmt(g.distance / g.runs, 2) << ','
        << fmt(g.sim_time / g.runs, 2) << ',' << fmt(g.max_sim_time, 2) << ','
        << fmt(g.wall_time > 0 ? g.sim_time / g.wall_time : 0.0, 1) << ','
        << fmt(median(g.sim_times), 2) << ',' << fmt(median(g.distance_over_oracle), 3) << ','
        << fmt(median(g.time_over_oracle), 3) << ',' << fmt(median(g.spl), 3) << ','
        << fmt(median(g.last_marble_s), 2) << ',' << g.closed_doors << ',' << g.closed_doors_seen
        << ',' << g.closed_doors_found << ',' << g.closed_doors_reachable << ','
        << g.closed_doors_handled << '\n';
  return out.str();
}

std::string missionRunLine(const MissionRunRow& r) {
  const RunSummary& s = r.summary;
  std::ostringstream line;
  line << "eval mission: " << r.map << " " << r.variant << " seed " << r.seed << ": "
       << s.marbles_mapped_within_0_3m << "/" << s.marbles_total << " mapped, "
       << s.marbles_collected << " collected, " << s.collisions << " collisions, "
       << fmt(s.sim_time_s, 0) << " sim s, " << fmt(efficiencyFigure(s, "distance_over_oracle"), 2)
       << "x the oracle's distance, " << fmt(s.real_time_factor, 0) << "x\n";
  return line.str();
}

std::vector<std::string> missionOutputFiles() {
  // Not runs/: each run there is a child `marblebot run` publishing its own folder.
  return {"mission_runs.csv", "mission_summary.csv", "mission.png"};
}

void writeMissionOutputs(const MissionResults& results, const MissionExperimentOptions& o,
                         const OutputDirectory& out) {
  out.writeText("mission_runs.csv", missionRunsCsv(results.runs));
  out.writeText("mission_summary.csv", missionSummaryCsv(results.table));
  BarChart chart;
  chart.title = "eval mission: " + std::to_string(o.runs) + " seeds per map and variant";
  chart.y_label = "share of the marbles / of the runs";
  ChartSeries mapped{"mapped within 0.3 m", {}}, collected{"collected", {}},
      complete{"missions complete", {}}, collided{"runs with collision", {}};
  for (const MissionAggregate& g : results.table) {
    chart.categories.push_back(g.map + " " + g.variant);
    mapped.values.push_back(g.mapped_03 / g.marbles);
    collected.values.push_back(g.collected / g.marbles);
    complete.values.push_back(static_cast<double>(g.mission_complete) / g.runs);
    collided.values.push_back(static_cast<double>(g.runs_with_collision) / g.runs);
  }
  chart.series = {mapped, collected, complete, collided};
  chart.reference_line = 0.9;
  writeBarChartPng(chart, out.temporaryPath("mission.png"));
  out.commit("mission.png");
}

}  // namespace marblebot::eval
