#include "marblebot/runner/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "marblebot/core/error.h"
#include "marblebot/core/random.h"
#include "marblebot/localization/monte_carlo_localizer.h"
#include "marblebot/map/raster.h"
#include "marblebot/mission/behaviours.h"
#include "marblebot/mission/mission.h"
#include "marblebot/planning/path_planner.h"
#include "marblebot/report/output_directory.h"
#include "marblebot/report/run_video.h"
#include "marblebot/runner/episode.h"
#include "marblebot/runner/observers.h"
#include "marblebot/runner/oracle_tour.h"
#include "marblebot/vision/marble_vision.h"

#ifndef MARBLEBOT_VERSION
#define MARBLEBOT_VERSION "0.0.0"
#endif

namespace marblebot {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string formatPoint(double x, double y) {
  std::ostringstream out;
  out << "(" << x << ", " << y << ")";
  return out.str();
}

std::vector<MarbleRecord> marbleRecords(const Simulator& sim) {
  std::vector<MarbleRecord> records;
  for (const Marble& m : sim.marbles()) {
    MarbleRecord r;
    r.id = m.id;
    r.truth = m.position;
    r.collected = m.collected;
    r.collected_at_s = m.collected_at_s;
    records.push_back(r);
  }
  return records;
}

// The mission's plan and map for the reports: mapped marbles matched to the truth, nodes.
struct MissionOutputs {
  std::vector<Point2> mapped;
  std::vector<Point2> false_marbles;
  std::vector<Point2> route;  // start, then the nodes in visiting order
  std::vector<Point2> visited, skipped;
  const std::vector<std::vector<Point2>>* outlines = nullptr;
};

// A mapped marble within this of a true one counts as that marble (m); the tolerance
// (0.3 m) is reported as its own figure.
constexpr double kMarbleMatchGate = 1.0;
constexpr double kMarbleTolerance = 0.3;

MissionOutputs missionOutputs(const Mission& mission, const MarbleVision* vision,
                              const Pose2& start, std::vector<MarbleRecord>& marbles) {
  MissionOutputs o;
  if (vision)  // the robot's marble map, less what the mission found is not a marble
    for (std::size_t i = 0; i < vision->map().marbles().size(); ++i)
      if (!mission.marbleRejected(i)) o.mapped.push_back(vision->map().marbles()[i].position);
  for (int i : matchMappedMarbles(marbles, o.mapped, kMarbleMatchGate))
    o.false_marbles.push_back(o.mapped[i]);
  o.route.push_back({start.x, start.y});
  for (int id : mission.routeOrder()) o.route.push_back(mission.nodes()[id].position);
  for (const NodeRecord& n : mission.nodes()) {
    if (n.visited) o.visited.push_back(n.position);
    if (n.skipped) o.skipped.push_back(n.position);
  }
  o.outlines = &mission.roomOutlines();
  return o;
}

// Sum of the lengths of every path the mission planned and followed (m).
double plannedLength(const Mission& mission) {
  double length = 0.0;
  for (const std::vector<Point2>& path : mission.pathsDriven()) length += pathLength(path);
  return length;
}

void summariseMission(const Mission& mission, const MarbleVision* vision, const MissionOutputs& o,
                      const std::vector<MarbleRecord>& marbles, const Config& config,
                      RunSummary& s) {
  s.has_mission = true;
  s.route = mission.routeDescription();
  s.mission_phase = missionPhaseName(mission.phase());
  s.rooms_total = static_cast<int>(mission.nodes().size());
  s.rooms_visited = static_cast<int>(o.visited.size());
  for (const NodeRecord& n : mission.nodes()) s.rooms_passed += n.passed;
  double error_sum = 0.0;
  for (const MarbleRecord& m : marbles) {
    if (!m.mapped) continue;
    ++s.marbles_mapped;
    s.marbles_mapped_within_0_3m += m.error_m <= kMarbleTolerance;
    error_sum += m.error_m;
  }
  if (s.marbles_mapped > 0) s.marble_position_error_m = error_sum / s.marbles_mapped;
  s.marbles_false = vision ? static_cast<int>(o.false_marbles.size()) : -1;
  const double detections = vision ? vision->detectionsKept() : 0;
  const double dropped = vision ? vision->detectionsDropped() : 0;
  const MissionCounters& c = mission.counters();
  s.mission = {{"nodes_skipped", c.skipped_nodes},
               {"marbles_fetched", c.fetched_marbles},
               {"marbles_left_unreachable", c.skipped_marbles},
               {"collector_triggers", c.collector_triggers},
               {"plans", c.plans},
               {"plan_failures", c.plan_failures},
               {"straight_fallbacks", c.straight_fallbacks},
               {"stuck_backoffs", c.stuck_backoffs},
               {"relocalizations", c.relocalizations},
               {"decisions", c.decisions},
               {"avoidance_decisions", c.avoidance_ticks},
               {"camera_frames", c.frames},
               {"detections", detections},
               {"detections_dropped", dropped},
               {"planned_length_m", plannedLength(mission)}};
  // Issue #18's strategies' counters, where they are on (the summary is otherwise as before).
  const MissionConfig& rules = config.mission;
  if (rules.skip_seen_nodes) s.mission.emplace_back("nodes_passed_seen", c.nodes_passed);
  if (rules.view_turns) s.mission.emplace_back("view_turns_not_needed", c.view_turns_skipped);
  if (rules.view_turns || rules.skip_seen_nodes)
    s.mission.emplace_back("view_covered_share", mission.viewCoveredShare());
  if (rules.fetch_on_the_way) s.mission.emplace_back("fetched_on_the_way", c.fetched_on_the_way);
  if (rules.reject_unround_marbles) s.mission.emplace_back("marbles_rejected", c.marbles_rejected);
  if (rules.watch_doorways) s.mission.emplace_back("doorways_seen_closed", c.doorways_seen_closed);
  if (rules.slow_for_unexplained_m > 0.0)
    s.mission.emplace_back("slowed_for_unexplained_decisions", c.slowed_for_unexplained_ticks);
  if (rules.mark_when_stuck) s.mission.emplace_back("stuck_marked", c.stuck_marked);
  if (c.passages_blocked > 0 || config.world.realistic()) {
    s.mission.emplace_back("passages_blocked", c.passages_blocked);
    s.mission.emplace_back("goals_left_for_later", c.goals_left_for_later);
  }
  for (const MissionEvent& e : mission.events()) s.events.emplace_back(e.t_s, e.text);
}

// The run against the oracle that knew where the marbles were (evaluation: ground truth).
std::vector<std::pair<std::string, double>> missionEfficiency(
    const RunRequest& request, const std::vector<MarbleRecord>& marbles, const RunSummary& s) {
  const Config& c = request.config;
  const DistanceField field = request.field ? *request.field : DistanceField(request.map->grid);
  std::vector<Point2> positions;
  for (const MarbleRecord& m : marbles) positions.push_back(m.truth);
  const OracleTour oracle =
      oracleTour(request.map->grid, field, {request.start.x, request.start.y}, positions,
                 c.robot.radius_m + c.rooms.clearance_margin_m,
                 c.robot.radius_m + c.marbles.radius_m, c.rooms.geodesic_cell_m, c.sim.seed);
  return efficiencyFigures(oracle, c.control.max_speed_m_s, s.distance_m, s.sim_time_s, marbles);
}

// What a colour is called in the realistic world's distractors (sim/world_changes.cpp's).
std::string colourName(const Distractor& d) {
  if (d.r > 150 && d.g < 100 && d.b < 100) return "red";
  if (d.g > d.r && d.g > d.b) return "green";
  if (d.b > d.r && d.b > d.g) return "blue";
  if (d.r > 150 && d.g > 150) return "yellow";
  return "grey";
}

std::string distractorName(const Distractor& d) {
  switch (d.shape) {
    case Distractor::Shape::kBox:
      return colourName(d) + " box";
    case Distractor::Shape::kCylinder:
      return colourName(d) + " cylinder";
    case Distractor::Shape::kSphere:
      return colourName(d) + " sphere";
  }
  return "distractor";
}

// Each falsely mapped marble against the realistic world (ground truth): the nearest
// distractor, unmapped box or true marble, by its centre, within 2 m ("none" beyond).
std::vector<RunSummary::FalseMarbleRecord> falseMarbleRecords(const std::vector<Point2>& falses,
                                                              const WorldChanges& w,
                                                              const Simulator& sim) {
  constexpr double kNearWithinM = 2.0;
  std::vector<RunSummary::FalseMarbleRecord> records;
  for (const Point2& at : falses) {
    RunSummary::FalseMarbleRecord r{at, "none", kNearWithinM};
    const auto consider = [&](Point2 p, const std::string& name) {
      if (distance(at, p) < r.near_m) r = {at, name, distance(at, p)};
    };
    for (const Distractor& d : w.distractors) consider(d.at, distractorName(d));
    for (const WorldBox& b : w.unmapped_boxes) consider(b.centre, "unmapped box");
    for (const Marble& m : sim.marbles()) consider(m.position, "marble");
    if (r.near == "none") r.near_m = -1.0;
    records.push_back(r);
  }
  return records;
}

void writeOutputs(const RunRequest& request, const OutputDirectory& out, const Episode& episode,
                  const Mission* mission, const OverviewPath& path, RunSummary& summary) {
  const auto t0 = Clock::now();
  const Simulator& sim = episode.simulator();
  std::vector<MarbleRecord> marbles = marbleRecords(sim);
  MissionOutputs plan;
  if (mission) {
    plan = missionOutputs(*mission, episode.vision(), request.start, marbles);
    summariseMission(*mission, episode.vision(), plan, marbles, request.config, summary);
    summary.efficiency = missionEfficiency(request, marbles, summary);
    if (const WorldChanges* w = episode.worldChanges())
      summary.false_marbles = falseMarbleRecords(plan.false_marbles, *w, sim);
  }
  out.writeText("config.yaml", configToYaml(request.config));
  out.writeText("marbles.csv", marblesCsv(marbles));
  OverviewContent overview;
  overview.grid = &request.map->grid;
  overview.path = &path;
  overview.marbles = &marbles;
  overview.collisions = &sim.collisionPoints();
  overview.marble_radius_m = request.config.marbles.radius_m;
  overview.robot_radius_m = request.config.robot.radius_m;
  if (const WorldChanges* world = episode.worldChanges()) overview.world_grid = &world->grid;
  std::vector<Point2> people;
  for (const Person& p : sim.people()) people.push_back(p.position);
  if (!people.empty()) overview.people = &people;
  overview.person_radius_m = request.config.world.person_radius_m;
  if (!sim.glassSeenThrough().empty()) overview.glass = &sim.glassSeenThrough();
  if (mission) {
    overview.room_outlines = plan.outlines;
    overview.route = &plan.route;
    overview.visited_nodes = &plan.visited;
    overview.skipped_nodes = &plan.skipped;
    overview.false_marbles = &plan.false_marbles;
  }
  std::ostringstream title;
  title << summary.map << "  seed " << summary.seed << "  " << std::fixed;
  title.precision(0);
  title << summary.sim_time_s << " s  collisions " << summary.collisions;
  if (mission)
    title << "  rooms " << summary.rooms_visited << "/" << summary.rooms_total << "  mapped "
          << summary.marbles_mapped_within_0_3m << "/" << summary.marbles_total << " (0.3 m)";
  title << "  collected " << summary.marbles_collected << "/" << summary.marbles_total;
  overview.title = title.str();
  writeOverviewPng(overview, request.config.output.overview_max_px, out.file("overview.png"));
  if (request.write_extra_outputs) request.write_extra_outputs(episode, out);
  summary.profile.emplace_back("output", secondsSince(t0));
  out.writeText("summary.json", summaryJson(summary));  // last: marks a finished write
}

// The behaviour `run` drives: the mission (built from the map and the known start only), or
// the reactive wander when no route is asked for.
std::unique_ptr<Behaviour> makeBehaviour(const RunRequest& request, const DistanceField& field) {
  const Config& config = request.config;
  if (request.behaviour.mission)
    return std::make_unique<Mission>(request.map->grid, field, missionSetupFromConfig(config),
                                     request.behaviour.options, request.start);
  return std::make_unique<ReactiveWanderBehaviour>(config.wander, config.robot,
                                                   RandomStream(config.sim.seed, "behaviour"));
}

double observerSeconds(const EpisodeProfile& p, const std::string& name) {
  for (const auto& [observer, seconds] : p.observers_s)
    if (observer == name) return seconds;
  return 0.0;
}

// A closed door counts as found when a passage the mission marked blocked passes this close to
// its middle (m): the door leaf is the wall line between its ends.
constexpr double kDoorFoundWithinM = 0.5;

// The nearest of the mission's skipped nodes to p (m; -1 when it skipped none).
double nearestSkippedNode(const std::vector<NodeRecord>& nodes, Point2 p) {
  double nearest = -1.0;
  for (const NodeRecord& n : nodes)
    if (n.skipped && (nearest < 0.0 || distance(n.position, p) < nearest))
      nearest = distance(n.position, p);
  return nearest;
}

// The closed doors of the world (ground truth), each with whether the mission marked it blocked,
// how the lidar saw it (`sightings`, one per door), whether the robot could reach it
// (`reachable`, one per door) and the mission's nearest skipped node.
std::vector<RunSummary::ClosedDoorRecord> closedDoorsFound(
    const std::vector<ClosedDoor>& doors, const Mission& mission,
    const std::vector<ClosedDoorSightings::Sighting>& sightings,
    const std::vector<bool>& reachable) {
  const std::vector<PassageRecord> passages = mission.blockedPassages();
  std::vector<RunSummary::ClosedDoorRecord> records;
  for (std::size_t d = 0; d < doors.size(); ++d) {
    const ClosedDoor& door = doors[d];
    RunSummary::ClosedDoorRecord& r = records.emplace_back();
    r.middle = door.middle();
    for (const PassageRecord& p : passages)
      r.found = r.found || distanceToSegment(door.middle(), p.a, p.b) <= kDoorFoundWithinM;
    if (d < sightings.size()) {
      r.seen_scans = sightings[d].scans;
      r.seen_from_m = sightings[d].nearest_m;
    }
    r.reachable = reachable[d];
    r.skipped_node_m = nearestSkippedNode(mission.nodes(), r.middle);
  }
  return records;
}

// How many of the closed-door records `count` says yes to.
template <typename Predicate>
double doorsWhere(const std::vector<RunSummary::ClosedDoorRecord>& doors, Predicate count) {
  return static_cast<double>(std::count_if(doors.begin(), doors.end(), count));
}

// The realistic profile's world against the map (issue #19; ground truth), into s.world.
void summariseRealisticWorld(const RunRequest& request, const Simulator& sim, const WorldChanges& w,
                             const Mission* mission, const ClosedDoorSightings& sightings,
                             RunSummary& s) {
  const Config& config = request.config;
  s.world.emplace_back("realistic_unmapped_boxes", w.unmapped_boxes.size());
  s.world.emplace_back("realistic_moved_obstacles", w.moved_obstacles.size());
  s.world.emplace_back("realistic_doors_in_map", w.doors_found);
  s.world.emplace_back("realistic_closed_doors", w.closed_doors.size());
  if (mission) {
    s.closed_doors =
        closedDoorsFound(w.closed_doors, *mission, sightings.sightings(),
                         reachableDoors(w.body_grid, config.robot.radius_m, request.start,
                                        w.closed_doors, RunSummary::kDoorReachM));
    using Door = RunSummary::ClosedDoorRecord;
    s.world.emplace_back("realistic_closed_doors_found",
                         doorsWhere(s.closed_doors, [](const Door& d) { return d.found; }));
    s.world.emplace_back("realistic_closed_doors_seen",
                         doorsWhere(s.closed_doors, [](const Door& d) {
                           return d.seen_scans >= RunSummary::kDoorSeenScans;
                         }));
    s.world.emplace_back("realistic_closed_doors_reachable",
                         doorsWhere(s.closed_doors, [](const Door& d) { return d.reachable; }));
    s.world.emplace_back("realistic_closed_doors_handled",
                         doorsWhere(s.closed_doors, [](const Door& d) { return d.handled(); }));
  }
  // Marbles the robot can touch in this world at all (closed doors can shut some in).
  std::vector<Point2> marbles;
  for (const Marble& m : sim.marbles()) marbles.push_back(m.position);
  s.world.emplace_back("realistic_marbles_reachable",
                       reachableMarbles(w.body_grid, config.robot.radius_m, request.start, marbles,
                                        config.marbles.radius_m));
  // People (issue #19): a contact a person began with a robot that was not driving into it
  // is not a collision (person_contacts); person_collisions: the collisions (of `collisions`)
  // in which the robot drove into a person.
  s.world.emplace_back("realistic_people", sim.people().size());
  s.world.emplace_back("realistic_person_contacts", sim.personContactCount());
  s.world.emplace_back("realistic_person_collisions", sim.personCollisionCount());
  // Only with glass, so a map without it writes what it wrote before.
  if (sim.info().glass_cells > 0)
    s.world.emplace_back("realistic_glass_cells", sim.info().glass_cells);
}

// What summary.json says of the run itself, the world and the profile.
void summariseRun(const RunRequest& request, const Episode& episode, const RunMetrics& metrics,
                  const ClosedDoorSightings& door_sightings, const Mission* mission,
                  RunSummary& s) {
  const Config& config = request.config;
  const Simulator& sim = episode.simulator();
  s.version = MARBLEBOT_VERSION;
  s.seed = config.sim.seed;
  s.map = request.map->source_path;
  s.command = request.command;
  s.sim_time_s = sim.time();
  s.time_limit_s = static_cast<double>(episode.maxTicks()) * config.sim.dt_s;
  s.ticks = sim.ticks();
  s.collisions = sim.collisionCount();
  s.collision_log = metrics.collisions();
  s.distance_m = metrics.distanceM();
  s.modules = request.modules;
  s.marbles_total = static_cast<int>(sim.marbles().size());
  s.marbles_collected = collectedMarbles(sim);
  s.localization_mode = localizationModeName(request.localization);
  s.localization = metrics.localization();
  s.odometry_final_error_m = distance(sim.truePose(), episode.lastTick().odometry_world);
  s.start = request.start;
  if (const MonteCarloLocalizer* filter = episode.filter()) {
    const LocalizationSummary& f = filter->summary();
    s.localization_status = toString(filter->status());
    s.localization_filter = {{"updates", static_cast<double>(f.updates)},
                             {"resamples", static_cast<double>(f.resamples)},
                             {"recoveries", static_cast<double>(f.recoveries)},
                             {"particles_min", static_cast<double>(f.particles_min)},
                             {"particles_max", static_cast<double>(f.particles_max)},
                             {"particles_mean", f.particles_mean}};
  }
  const SimulatorProfile& sp = sim.profile();
  const EpisodeProfile& ep = episode.profile();
  const double planning_s = mission ? mission->planningSeconds() : 0.0;
  s.profile = {{"sim_motor", sp.motor_s},
               {"sim_physics", sp.physics_s},
               {"sim_lidar", sp.lidar_s},
               {"sim_odometry", sp.odometry_s},
               {"mission_setup", ep.behaviour_setup_s},
               {"localization", ep.localize_s + observerSeconds(ep, "carmen_log")},
               {"camera_render", ep.camera_render_s},
               {"vision", ep.vision_s},
               {"planning", planning_s},
               {"behaviour", ep.decide_s - planning_s},
               {"live_view", observerSeconds(ep, "live_view")},
               {"record", observerSeconds(ep, "record") + observerSeconds(ep, "metrics")}};
  if (const MonteCarloLocalizer* filter = episode.filter()) {
    s.profile.emplace_back("localization_update_mean", filter->summary().update_time_mean_s);
    s.profile.emplace_back("localization_update_max", filter->summary().update_time_max_s);
  }
  const MotorIntegratorStats& ms = sim.motorStats();
  s.world = {{"wall_boxes", sim.info().wall_boxes},
             {"lidar_box2d_caster", sim.info().box2d_caster ? 1.0 : 0.0},
             {"lidar_grid_cost_us_per_beam", sim.info().grid_cast_cost_us},
             {"lidar_box2d_cost_us_per_beam", sim.info().box2d_cast_cost_us},
             {"scans", static_cast<double>(sp.scans)},
             {"motor_reinitialisations", static_cast<double>(ms.reinitialisations)},
             {"motor_internal_steps", static_cast<double>(ms.internal_steps)},
             {"motor_skipped_at_rest", static_cast<double>(ms.skipped_at_rest)}};
  if (const WorldChanges* w = episode.worldChanges())
    summariseRealisticWorld(request, sim, *w, mission, door_sightings, s);
}

}  // namespace

void checkMapFitsRobot(const LoadedMap& map, const DistanceField& field, double robot_radius_m) {
  if (map.grid.freeCellCount() == 0)
    throw InputError(map.source_path +
                     ": the map has no free space (every cell is a wall or unknown)");
  if (field.maxDistance() < robot_radius_m) {
    std::ostringstream message;
    message << map.source_path << ": no free space where the robot fits (largest clearance "
            << field.maxDistance() << " m; robot.radius_m is " << robot_radius_m << " m)";
    throw InputError(message.str());
  }
}

namespace {

// Bytes per cell of the route's geodesic grid: passable and move flags, and the distance,
// settled and wanted arrays of each search (rooms/route.cpp).
constexpr double kGeodesicBytesPerCell = 24.0;
// Bytes per shortlisted candidate of the global search (score + pose), buffer of two.
constexpr double kCandidateBytes = 2.0 * 32.0;

[[noreturn]] void refuseMemory(const std::string& map_name, const std::string& key, double value,
                               double bytes) {
  std::ostringstream message;
  message << key << " = " << value << " on " << map_name << " would need about "
          << std::llround(bytes / (1024.0 * 1024.0)) << " MB; at most "
          << std::llround(kMemoryBudgetBytes / (1024.0 * 1024.0)) << " MB is allowed";
  throw InputError(message.str());
}

}  // namespace

void checkMemoryBudget(const Config& config, const LoadedMap& map) {
  const double cell = config.rooms.geodesic_cell_m;
  const double geodesic = std::ceil(map.grid.widthMetres() / cell) *
                          std::ceil(map.grid.heightMetres() / cell) * kGeodesicBytesPerCell;
  if (geodesic > kMemoryBudgetBytes)
    refuseMemory(map.source_path, "rooms.geodesic_cell_m", cell, geodesic);
  const LocalizationConfig& l = config.localization;
  const double shortlist = static_cast<double>(l.max_particles) * l.global_shortlist_factor;
  if (shortlist * kCandidateBytes > kMemoryBudgetBytes)
    refuseMemory(map.source_path, "localization.global_shortlist_factor", l.global_shortlist_factor,
                 shortlist * kCandidateBytes);
}

Pose2 chooseStartPose(const std::optional<Pose2>& requested, const LoadedMap& map,
                      const DistanceField& field, double robot_radius_m) {
  std::optional<Pose2> start = requested ? requested : map.start_pose;
  const std::string origin = requested ? "--start" : map.source_path + ": start";
  if (!start) {
    start = defaultStartPose(map.grid, field, robot_radius_m);
    if (!start) throw InputError(map.source_path + ": no free place where the robot fits");
    return *start;
  }
  if (!start->isFinite()) throw InputError(origin + ": start pose must be finite numbers");
  const CellIndex cell = map.grid.worldToCell({start->x, start->y});
  if (!map.grid.contains(cell))
    throw InputError(origin + " " + formatPoint(start->x, start->y) + " is outside the map");
  const double clearance = field.atWorld({start->x, start->y});
  if (clearance < robot_radius_m) {
    std::ostringstream message;
    message << origin << " " << formatPoint(start->x, start->y)
            << (clearance <= 0 ? " is inside a wall" : " is too close to a wall") << " (clearance "
            << clearance << " m); expected a free place at least " << robot_radius_m
            << " m from any wall";
    throw InputError(message.str());
  }
  start->theta = normalizeAngle(start->theta);
  return *start;
}

namespace {

// Closed doors are judged as seen by the lidar from this close (m): the doorway watch's default
// range (src/mission/doorway_watch.h, max_range_m), so a door seen farther off was out of its
// reach.
constexpr double kDoorSightRangeM = 6.0;

// The observers that write files while the run goes: the trajectory (streamed), the CARMEN
// log (a side file), the live view and video.
struct RunRecorders {
  RunRecorders(const RunRequest& request, const OutputDirectory& out)
      : trajectory(TrajectoryRecorder::everyFor(request.config.output.trajectory_rate_hz,
                                                request.config.sim.dt_s),
                   TrajectoryRecorder::Layout::kStartTicksEnd),
        files(out.file("trajectory.csv"), out.file("groundtruth.tum"), out.file("estimate.tum")),
        path(request.map->grid, request.config.output.overview_max_px),
        door_sightings(request.map->grid, kDoorSightRangeM) {
    trajectory.streamTo(&files, &path);
    if (!request.carmen_log_path.empty())
      carmen_log = std::make_unique<CarmenLogWriter>(request.carmen_log_path);
  }
  void addLiveView(const RunRequest& request, const OutputDirectory& out) {
    if (request.video_path.empty() && !request.gui) return;
    const Config& config = request.config;
    const std::string video_file = request.video_path.empty() ? "" : out.file("video.mp4");
    live_view = std::make_unique<LiveView>(request.map->grid, config.marbles.radius_m,
                                           config.robot.radius_m, video_file, request.gui,
                                           1.0 / config.mission.video_frame_interval_s);
    live_recorder = std::make_unique<LiveViewRecorder>(*live_view, config.camera,
                                                       config.mission.video_frame_interval_s);
  }
  void observe(const RunRequest& request, Episode& episode, bool show_progress) {
    episode.addObserver(trajectory);
    episode.addObserver(metrics);
    episode.addObserver(door_sightings);
    if (carmen_log) episode.addObserver(*carmen_log);
    if (live_recorder) episode.addObserver(*live_recorder);
    // After the recorders, as a kidnapping observer (eval localization) moves the robot.
    for (TickObserver* observer : request.observers) episode.addObserver(*observer);
    if (show_progress) episode.addObserver(progress);
  }
  /// Closes the streams; a video without a frame is not kept.
  void close(const RunRequest& request, const OutputDirectory& out) {
    files.close();
    if (!live_view) return;
    live_view->close();
    std::error_code ignored;
    if (!request.video_path.empty() && live_view->frames() == 0)
      std::filesystem::remove(out.file("video.mp4"), ignored);
  }

  TrajectoryRecorder trajectory;
  TrajectoryFiles files;
  OverviewPath path;
  RunMetrics metrics;
  ClosedDoorSightings door_sightings;
  std::unique_ptr<CarmenLogWriter> carmen_log;
  std::unique_ptr<LiveView> live_view;
  std::unique_ptr<LiveViewRecorder> live_recorder;
  ProgressLine progress;
};

EpisodeSpec episodeSpec(const RunRequest& request) {
  EpisodeSpec spec;
  spec.grid = &request.map->grid;
  spec.glass = &request.map->glass;
  spec.config = request.config;
  spec.start = request.start;
  spec.localization = request.localization;
  spec.global_localization = request.global_localization;
  spec.vision = request.behaviour.mission && request.behaviour.options.vision;
  spec.parallel_setup = true;  // makeBehaviour is plain C++ on the request and the field
  return spec;
}

}  // namespace

RunOutcome runMission(const RunRequest& request) {
  MB_ASSERT(request.map != nullptr, "run request without a map");
  const auto wall_start = Clock::now();
  // Outputs go to a temporary folder first (report/output_directory.h): a failure below leaves
  // the previous run's files as they were. The folder and the CARMEN log are checked before
  // the world is built.
  OutputDirectory out(request.out_dir, runOutputFiles());
  RunRecorders recorders(request, out);
  const DistanceField field = request.field ? *request.field : DistanceField(request.map->grid);
  EpisodeSpec spec = episodeSpec(request);
  spec.field = &field;
  Episode episode(spec, [&request, &field] { return makeBehaviour(request, field); });
  const auto* mission = dynamic_cast<const Mission*>(&episode.behaviour());
  recorders.addLiveView(request, out);
  recorders.observe(request, episode, request.show_progress);

  const std::string exit_reason = episode.run(request.stop_requested);

  RunOutcome outcome;
  outcome.completed = exit_reason != "interrupted";
  outcome.exit_reason = exit_reason;
  RunSummary& s = outcome.summary;
  summariseRun(request, episode, recorders.metrics, recorders.door_sightings, mission, s);
  s.completed = outcome.completed;
  s.exit_reason = exit_reason;
  s.wall_time_s = secondsSince(wall_start);
  s.real_time_factor = s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0;
  recorders.close(request, out);
  writeOutputs(request, out, episode, mission, recorders.path, s);
  out.publish();
  // A side file that fails costs only itself: the run's outputs are already in place.
  if (recorders.carmen_log) recorders.carmen_log->finish();
  return outcome;
}

}  // namespace marblebot
