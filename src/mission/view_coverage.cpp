#include "view_coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace marblebot::mission_detail {

double CoveringTurn::totalRad() const {
  return std::abs(first_rad) + std::abs(second_rad);
}

CoveringTurn smallestCoveringTurn(const std::vector<double>& relative_bearings_rad,
                                  double half_fov_rad, std::optional<double> next_heading_rad,
                                  double next_turn_weight) {
  constexpr double kTwoPi = 2.0 * kPi;
  // Counter-clockwise angle from the heading, [0, 2 pi), of each bearing not in view now.
  std::vector<double> ccw;
  for (double bearing : relative_bearings_rad) {
    double a = std::fmod(bearing, kTwoPi);
    if (a < 0.0) a += kTwoPi;
    if (a > half_fov_rad && kTwoPi - a > half_fov_rad) ccw.push_back(a);
  }
  if (ccw.empty()) return {};
  std::sort(ccw.begin(), ccw.end());
  // The cost of a plan: its turn, and the turn from where it ends to the next heading.
  CoveringTurn best;
  double best_cost = std::numeric_limits<double>::infinity();
  const auto consider = [&](const CoveringTurn& turn) {
    double cost = turn.totalRad();
    if (next_heading_rad)
      cost += next_turn_weight *
              std::abs(angleDifference(*next_heading_rad, turn.first_rad + turn.second_rad));
    if (cost < best_cost) best_cost = cost, best = turn;
  };
  // The k nearest counter-clockwise are reached turning left by L, the rest turning right by R;
  // both sides: one first and back past the start to the other. k runs over every split.
  const std::size_t n = ccw.size();
  for (std::size_t k = 0; k <= n; ++k) {
    const double left = k > 0 ? ccw[k - 1] - half_fov_rad : 0.0;
    const double right = k < n ? kTwoPi - ccw[k] - half_fov_rad : 0.0;
    if (left <= 0.0) {
      consider({-right, 0.0});
    } else if (right <= 0.0) {
      consider({left, 0.0});
    } else {
      consider({left, -(left + right)});
      consider({-right, right + left});
    }
  }
  return best;
}

ViewCoverage::ViewCoverage(const OccupancyGrid& grid, const DistanceField& field,
                           const ViewCoverageOptions& options)
    : grid_(grid),
      options_(options),
      view_rays_(grid, options.range_m),
      frame_rays_(grid, options.frame_range_m),
      place_(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0),
      covered_(place_.size(), 0),
      in_sight_(options.whole_marble ? place_.size() : 0, 0) {
  for (int row = 0; row < grid.rows(); ++row)
    for (int col = 0; col < grid.cols(); ++col) {
      const CellIndex c{col, row};
      if (!grid.isFree(c) || field.at(c) < options.marble_radius_m) continue;
      place_[static_cast<std::size_t>(row) * grid.cols() + col] = 1;
      ++places_;
    }
}

void ViewCoverage::markFrame(const Pose2& camera_pose, const std::vector<Point2>& marbles) {
  // Each marble in the field hides the angle its disc spans, beyond its near surface.
  struct Shadow {
    double bearing_rad, half_width_rad, range_m;
  };
  std::vector<Shadow> shadows;
  for (Point2 m : marbles) {
    const double dx = m.x - camera_pose.x, dy = m.y - camera_pose.y;
    const double d = std::hypot(dx, dy);
    if (d > options_.frame_range_m + options_.marble_radius_m) continue;
    if (d <= options_.marble_radius_m) {
      shadows.push_back({0.0, kPi, 0.0});  // the camera is at the marble: it sees nothing
      continue;
    }
    shadows.push_back({std::atan2(dy, dx), std::asin(options_.marble_radius_m / d),
                       d - options_.marble_radius_m});
  }
  const auto ray_range = [&](double angle) {
    double range = options_.frame_range_m;
    for (const Shadow& s : shadows)
      if (std::abs(angleDifference(angle, s.bearing_rad)) <= s.half_width_rad)
        range = std::min(range, s.range_m);
    return range;
  };
  const Point2 camera{camera_pose.x, camera_pose.y};
  const std::vector<std::uint32_t> seen =
      frame_rays_.visibleInFan(camera, camera_pose.theta, options_.half_fov_rad, ray_range);
  if (options_.whole_marble) stampSight(seen);
  for (std::uint32_t i : seen)
    if (place_[i] && !covered_[i] && (!options_.whole_marble || limbsInSight(camera, i)))
      covered_[i] = 1, ++covered_places_;
}

bool ViewCoverage::limbsInSight(Point2 camera, std::uint32_t place) const {
  const int cols = grid_.cols();
  const Point2 centre = placeCentre(place);
  const double dx = centre.x - camera.x, dy = centre.y - camera.y;
  const double d = std::hypot(dx, dy);
  if (d <= 0.0) return false;
  // Across the line of sight, to the left and to the right of the marble's centre.
  const double offset = options_.marble_radius_m;
  const double across_x = -dy / d * offset, across_y = dx / d * offset;
  for (const double side : {1.0, -1.0}) {
    const CellIndex limb =
        grid_.worldToCell({centre.x + side * across_x, centre.y + side * across_y});
    if (!grid_.contains(limb)) return false;
    if (in_sight_[static_cast<std::size_t>(limb.row) * cols + limb.col] != sight_stamp_)
      return false;
  }
  return true;
}

void ViewCoverage::stampSight(const std::vector<std::uint32_t>& cells) {
  ++sight_stamp_;
  for (std::uint32_t i : cells) in_sight_[i] = sight_stamp_;
}

ViewFrom ViewCoverage::viewFrom(Point2 p) {
  ViewFrom view;
  view.point = p;
  const std::vector<std::uint32_t> in_view = view_rays_.visibleFrom(p);
  if (options_.whole_marble) stampSight(in_view);
  for (std::uint32_t i : in_view) {
    if (!place_[i] || (options_.whole_marble && !limbsInSight(p, i))) continue;
    const Point2 centre = placeCentre(i);
    view.places.push_back(i);
    view.bearings_rad.push_back(static_cast<float>(std::atan2(centre.y - p.y, centre.x - p.x)));
  }
  return view;
}

void ViewCoverage::dropFramed(ViewFrom& view, const Pose2& camera_pose) const {
  std::size_t kept = 0;
  for (std::size_t k = 0; k < view.places.size(); ++k) {
    const std::uint32_t i = view.places[k];
    const Point2 centre = placeCentre(i);
    const double dx = centre.x - camera_pose.x, dy = centre.y - camera_pose.y;
    const double d = std::hypot(dx, dy);
    const double half_width =
        d > options_.marble_radius_m ? std::asin(options_.marble_radius_m / d) : kPi;
    const bool framed =
        std::abs(angleDifference(std::atan2(dy, dx), camera_pose.theta)) + half_width <=
        options_.half_fov_rad;
    if (framed) continue;
    view.places[kept] = i;
    view.bearings_rad[kept] = view.bearings_rad[k];
    ++kept;
  }
  view.places.resize(kept);
  view.bearings_rad.resize(kept);
}

std::vector<double> ViewCoverage::unseenBearings(const ViewFrom& view) const {
  const int bins = std::max(1, static_cast<int>(std::ceil(2.0 * kPi / options_.bin_rad)));
  const auto binOf = [&](double bearing) {
    const int b = static_cast<int>(std::floor((bearing + kPi) / (2.0 * kPi) * bins));
    return std::clamp(b, 0, bins - 1);
  };
  const double cell_area = grid_.resolution() * grid_.resolution();
  std::vector<double> unseen_area(bins, 0.0);
  for (std::size_t k = 0; k < view.places.size(); ++k)
    if (!covered_[view.places[k]]) unseen_area[binOf(view.bearings_rad[k])] += cell_area;
  std::vector<double> bearings;
  for (std::size_t k = 0; k < view.places.size(); ++k)
    if (!covered_[view.places[k]] &&
        unseen_area[binOf(view.bearings_rad[k])] >= options_.min_unseen_m2)
      bearings.push_back(view.bearings_rad[k]);
  return bearings;
}

Point2 ViewCoverage::placeCentre(std::uint32_t index) const {
  const int cols = grid_.cols();
  return grid_.cellCentre({static_cast<int>(index % cols), static_cast<int>(index / cols)});
}

bool ViewCoverage::coveredAt(Point2 p) const {
  const CellIndex c = grid_.worldToCell(p);
  return grid_.contains(c) && covered_[static_cast<std::size_t>(c.row) * grid_.cols() + c.col];
}

double ViewCoverage::coveredShare() const {
  return places_ > 0 ? static_cast<double>(covered_places_) / places_ : 0.0;
}

}  // namespace marblebot::mission_detail
