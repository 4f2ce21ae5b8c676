#include "leg_planner.h"

#include "blocked_passages.h"
#include "marblebot/map/raster.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace marblebot::mission_detail {

namespace {

using Clock = std::chrono::steady_clock;

// --planner straight: the chain's vertices are the room nodes and the room cells' centroids
// where the robot fits.
std::vector<Point2> chainVertices(const DistanceField& field, const RoomDecomposition& rooms,
                                  double clearance_m) {
  std::vector<Point2> vertices;
  for (const RoomNode& node : rooms.nodes) vertices.push_back(node.position);
  for (const RoomCell& cell : rooms.cells)
    if (field.atWorld(cell.centroid) >= clearance_m) vertices.push_back(cell.centroid);
  return vertices;
}

}  // namespace

LegPlannerOptions legPlannerOptions(const MissionSetup& s, bool ompl) {
  LegPlannerOptions o;
  o.planner = plannerOptionsFromConfig(s.robot, s.rooms, s.planning, s.seed,
                                       ompl ? PlannerKind::kOmpl : PlannerKind::kStraight);
  o.robot_radius_m = s.robot.radius_m;
  o.wide_margin_m = s.mission.wide_clearance_margin_m;
  o.comfortable_share = s.mission.comfortable_margin_share;
  o.planner.preferred_clearance_m = s.robot.radius_m + s.mission.wide_clearance_margin_m;
  o.planner.clearance_cost_weight = s.mission.clearance_cost_weight;
  o.valid_place_search_m = s.mission.valid_place_search_m;
  o.fine_lattice_cell_m = s.mission.fine_lattice_cell_m;
  return o;
}

LegPlanner::LegPlanner(const OccupancyGrid& grid, const DistanceField& field,
                       const RoomDecomposition& rooms, const LegPlannerOptions& options)
    : grid_(grid), field_(field), options_(options) {
  const PlannerOptions& narrow_options = options_.planner;
  // The order planners are made in is part of OMPL's random stream: wider, narrow, straight.
  for (double margin :
       {options_.wide_margin_m, options_.comfortable_share * options_.wide_margin_m}) {
    PlannerOptions wide = narrow_options;
    wide.clearance_m = options_.robot_radius_m + margin;
    if (wide.clearance_m > narrow_options.clearance_m + 1e-9)
      wider_.push_back(std::make_unique<PathPlanner>(grid, field, wide));
  }
  narrow_ = std::make_unique<PathPlanner>(grid, field, narrow_options);
  if (narrow_options.kind == PlannerKind::kOmpl) {
    PlannerOptions straight_options = narrow_options;
    straight_options.kind = PlannerKind::kStraight;
    straight_ = std::make_unique<PathPlanner>(grid, field, straight_options);
  } else {
    const double clearance = narrow_->options().clearance_m;
    chain_ = std::make_unique<StraightChainPlanner>(
        grid, field, chainVertices(field, rooms, clearance), clearance);
  }
}

LegPlanner::~LegPlanner() = default;

Point2 LegPlanner::lookoutPoint(Point2 node) const {
  const double comfortable =
      options_.robot_radius_m + options_.comfortable_share * options_.wide_margin_m;
  return nearestValid(node, comfortable).value_or(node);
}

std::optional<Point2> LegPlanner::nearestValid(Point2 p, double clearance_m) const {
  if (field_.atWorld(p) >= clearance_m) return p;
  const double step = grid_.resolution();
  const int reach = static_cast<int>(std::ceil(options_.valid_place_search_m / step));
  std::optional<Point2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const Point2 q{p.x + dx * step, p.y + dy * step};
      const double d = std::hypot(dx * step, dy * step);
      if (d < best_d && field_.atWorld(q) >= clearance_m) best_d = d, best = q;
    }
  return best;
}

Leg LegPlanner::plan(Point2 from, Point2 to) {
  const auto t0 = Clock::now();
  Leg leg;
  for (const auto& planner : wider_) {  // level 1
    const PlanResult r = planner->plan(from, to);
    if (r.ok()) {
      leg.path = r.waypoints;
      break;
    }
  }
  if (!leg.path) leg.path = planNarrow(from, to, leg.straight_fallback);
  planning_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
  return leg;
}

// Level 2b: the query again on the fine lattice, when configured and the planner is the grid
// one (OMPL's planners have no lattice); `coarse` is returned when that finds no path either.
PlanResult LegPlanner::planOnFineLattice(Point2 a, Point2 b, const PlanResult& coarse) {
  const PlannerOptions& narrow_options = narrow_->options();
  const bool grid_planner = narrow_options.kind == PlannerKind::kOmpl &&
                            narrow_options.algorithm == PlanningAlgorithm::kGrid;
  if (!grid_planner || !(options_.fine_lattice_cell_m > 0.0) ||
      options_.fine_lattice_cell_m >= narrow_options.grid_cell_m)
    return coarse;
  if (!fine_) {
    PlannerOptions fine_options = narrow_options;
    fine_options.grid_cell_m = options_.fine_lattice_cell_m;
    fine_ = std::make_unique<PathPlanner>(grid_, field_, fine_options);
  }
  const PlanResult fine = fine_->plan(a, b);
  return fine.ok() ? fine : coarse;
}

// Levels 2-4.
std::optional<std::vector<Point2>> LegPlanner::planNarrow(Point2 from, Point2 to,
                                                          bool& straight_fallback) {
  const double clearance = narrow_->options().clearance_m;
  const std::optional<Point2> a = nearestValid(from, clearance);
  const std::optional<Point2> b = nearestValid(to, clearance);
  if (!a || !b) return std::nullopt;
  PlanResult r = narrow_->plan(*a, *b);
  if (r.status == PlanStatus::kNoPath) r = planOnFineLattice(*a, *b, r);
  if (!r.ok() && r.status == PlanStatus::kNoPath && straight_) {
    const PlanResult s = straight_->plan(*a, *b);
    if (s.ok()) {
      straight_fallback = true;
      r = s;
    }
  }
  if (r.status == PlanStatus::kStraightBlocked && chain_) {
    const PlanResult c = chain_->plan(*a, *b);
    if (c.ok()) r = c;
  }
  if (!r.ok()) return std::nullopt;
  std::vector<Point2> waypoints = r.waypoints;
  if (distance(waypoints.front(), from) > 1e-9) {
    waypoints.insert(waypoints.begin(), from);
    // Moving to the valid place first could double back (a loop at the leg's start): head for
    // the next waypoint at once when that gets no closer to the walls than the robot already is.
    const double here = std::min(clearance, field_.atWorld(from));
    if (waypoints.size() >= 3 && segmentClearanceBound(grid_, field_, from, waypoints[2]) >= here)
      waypoints.erase(waypoints.begin() + 1);
  }
  return waypoints;
}

std::vector<double> roomBesidePath(const std::vector<Point2>& path, const DistanceField& field,
                                   double robot_radius_m) {
  constexpr double kStepM = 0.05;  // one map cell
  std::vector<double> room(path.size(), 0.0);
  double arc = 0.0;  // at path[i]
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) arc += distance(path[i - 1], path[i]);
    const double from = std::max(0.0, arc - kRoomBeforeVertexM);
    double least = INFINITY;
    for (const Point2& p : pathSamplesAhead(path, from, arc + kRoomAfterVertexM - from, kStepM))
      least = std::min(least, field.atWorld(p));
    if (!std::isfinite(least)) least = field.atWorld(path[i]);
    room[i] = std::max(0.0, least - robot_radius_m);
  }
  return room;
}

}  // namespace marblebot::mission_detail
