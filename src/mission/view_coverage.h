#pragma once
// What the camera has seen of the places a marble can be (issue #18, views instead of fixed
// look-arounds; private to the mission library). A place is a free map cell at least the
// marble radius from every wall surface (a marble's centre fits there). A camera frame taken
// from a trusted pose covers the places in its field of view, within the coverage range and in
// line of sight (rooms/visibility.h casts the rays). Asked at a view point, the coverage lists
// the places in view there that no frame has covered yet, grouped by bearing, and
// smallestCoveringTurn gives the least turn on the spot that brings them before the camera.
// Robot stack only: the map and the pose estimate, never where the marbles are.
#include <cstdint>
#include <optional>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/map/occupancy_grid.h"
#include "marblebot/rooms/visibility.h"

namespace marblebot::mission_detail {

struct ViewCoverageOptions {
  double range_m = 8.0;  ///< a view point's places are this close (rooms.coverage_range_m; m)
  /// A frame covers places up to this far (the detector's range, vision.max_range_m; m).
  double frame_range_m = 12.0;
  double half_fov_rad = 0.44;    ///< half the camera's field, less a margin for a marble's width
  double marble_radius_m = 0.5;  ///< places are at least this far from walls (m)
  /// Unseen places of a bearing bin worth turning for: at least this area (m^2); fewer are
  /// the rays' aliasing or slivers a marble does not fit in.
  double min_unseen_m2 = 0.25;
  double bin_rad = 0.0873;  ///< bearing bins (rad; 5 degrees)
  /// A frame covers a place only when a marble's whole width there is in its field and in
  /// line of sight: the points marble_radius_m to either side of
  /// the place, across the line of sight, are visible too. A marble glimpsed between two wall
  /// teeth of a scan, or cut by the image's edge, is not detected (its circle is broken).
  bool whole_marble = true;
};

/// A turn on the spot in at most two parts, counter-clockwise positive (rad): the first, then
/// the second back the other way. Both 0: nothing to turn for.
struct CoveringTurn {
  double first_rad = 0.0;
  double second_rad = 0.0;
  double totalRad() const;
};

/// The least total turn that brings every bearing (rad, relative to the current heading,
/// counter-clockwise) within half_fov_rad of the camera's axis at some moment, among turning
/// one way only and turning one way then back past the start the other way. Bearings within
/// half_fov_rad of the heading need no turn. With a next heading (relative, rad) the turn
/// after it, to that heading, counts too, at next_turn_weight per rad (the follower turns
/// faster than the look-around).
CoveringTurn smallestCoveringTurn(const std::vector<double>& relative_bearings_rad,
                                  double half_fov_rad,
                                  std::optional<double> next_heading_rad = std::nullopt,
                                  double next_turn_weight = 1.0);

/// The places in view from one point, with their bearings (world frame, rad).
struct ViewFrom {
  Point2 point{};
  std::vector<std::uint32_t> places;  ///< row-major map cells
  std::vector<float> bearings_rad;    ///< per place
};

class ViewCoverage {
 public:
  ViewCoverage(const OccupancyGrid& grid, const DistanceField& field,
               const ViewCoverageOptions& options);

  /// A camera frame from camera_pose (world frame) covered what its field shows, but for what
  /// the marbles at `marbles` (world m, those still in the world) hide behind them.
  void markFrame(const Pose2& camera_pose, const std::vector<Point2>& marbles = {});
  /// Whether some frame covered the place at `p` (false where no marble's centre fits).
  bool coveredAt(Point2 p) const;
  /// The places in view from `p` (360 degrees, within range); with whole_marble only those
  /// where a marble's whole width is in sight from `p` (a frame from there could cover them).
  ViewFrom viewFrom(Point2 p);
  /// Drops from `view` the places a frame from camera_pose had wholly in its field (the
  /// marble's width too). Those it did not cover are hidden from here (behind a wall's edge or
  /// a marble): a turn back to them would be in vain, and again after the next frame.
  void dropFramed(ViewFrom& view, const Pose2& camera_pose) const;
  /// The bearings (world frame, rad) of the unseen places of `view` in the bearing bins whose
  /// unseen places reach min_unseen_m2; empty when the view has nothing left worth turning for.
  std::vector<double> unseenBearings(const ViewFrom& view) const;
  /// Share of all places that some frame covered (for the report).
  double coveredShare() const;

 private:
  /// The centre of the map cell `index` (row-major).
  Point2 placeCentre(std::uint32_t index) const;
  /// whole_marble: marks `cells` as in sight now (a frame's, or a view point's).
  void stampSight(const std::vector<std::uint32_t>& cells);
  /// whole_marble: both sides of a marble at `place`, seen from `camera`, are in sight now.
  bool limbsInSight(Point2 camera, std::uint32_t place) const;

  const OccupancyGrid& grid_;
  ViewCoverageOptions options_;
  VisibilityMap view_rays_, frame_rays_;
  std::vector<std::uint8_t> place_;    ///< per map cell: a marble's centre fits there
  std::vector<std::uint8_t> covered_;  ///< per map cell: some frame covered it
  std::vector<std::uint32_t>
      in_sight_;  ///< per map cell: the last frame or view that saw it (whole_marble)
  std::uint32_t sight_stamp_ = 0;
  std::size_t places_ = 0, covered_places_ = 0;
};

}  // namespace marblebot::mission_detail
