#pragma once
// Whether a marble can stand where the marble map puts it, by the lidar's free space (private to
// the mission library; mission.see_through_search_m, issue #19). The camera maps a red cylinder
// or box smaller than a marble as one, often a few decimetres from the object; its returns are
// too short an arc for the circle check, but the beams beside and through it pass where any
// marble near the mapped place would stand. This is the space-carving argument of occupancy
// mapping (Thrun, Burgard, Fox, "Probabilistic Robotics", 9.2: a beam says the cells it passes
// through are free) applied to one round object of known radius and uncertain place.
#include "marblebot/core/pose.h"
#include "marblebot/core/sensors.h"

namespace marblebot::mission_detail {

struct MarblePlaceOptions {
  double marble_radius_m = 0.5;
  /// Centres tried: a square lattice of this pitch (m) within the search radius of the mapped
  /// place.
  double step_m = 0.05;
  /// A beam through the disc's rim this wide (m) says nothing: a marble's grazing beams may be
  /// mixed pixels that end behind it.
  double edge_m = 0.1;
  /// A beam sees through the disc when it returns more than this beyond where it enters it (m:
  /// the lidar's noise and the pose estimate's error).
  double slack_m = 0.1;
  /// This many beams through a disc rule a marble there out (a single one may be spurious).
  int min_beams = 2;
};

/// The beams of `scan` (from `scanner`, world pose; max-range readings left out: they may be
/// dropouts) that pass through the disc of `radius_m` round `centre` (world m) and return more
/// than `slack_m` beyond where they enter it.
int beamsSeeingThrough(const LaserScan& scan, const Pose2& scanner, Point2 centre, double radius_m,
                       double slack_m);

/// Whether no disc of the marble's radius (its rim of edge_m left out) centred within
/// `search_m` of `at` (world m) escapes min_beams beams of `scan` seeing through it: a marble
/// cannot stand anywhere near `at`. False when some place fits, or search_m is not positive.
bool noMarblePlaceFits(const LaserScan& scan, const Pose2& scanner, Point2 at, double search_m,
                       const MarblePlaceOptions& options);

}  // namespace marblebot::mission_detail
