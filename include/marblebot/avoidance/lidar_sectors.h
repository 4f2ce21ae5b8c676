#pragma once
// The fuzzy controller's inputs (seed section 5.1): the closest lidar range in a left, a centre
// and a right sector, the centre being about 1/5 of the field of view. Sanitised: no NaN and no
// infinity reaches the engine (fuzzylite silently ignores NaN in its min/max operators).
#include "marblebot/core/sensors.h"

namespace marblebot {

/// Closest range per sector (m, from the scanner), each in [0, max_range_m].
struct SectorRanges {
  double left_m = 0.0;
  double centre_m = 0.0;
  double right_m = 0.0;
};

/// Splits the scan by beam angle: |angle| <= centre_fraction * fov / 2 is the centre, larger
/// positive angles (CCW, the robot's left) the left, the rest the right. A beam with no return
/// (+inf), NaN, or a range beyond max_range_m counts as max_range_m; negative ranges as 0.
/// A sector with no beam at all reads max_range_m. centre_fraction in (0, 1).
SectorRanges extractSectors(const LaserScan& scan, double centre_fraction, double max_range_m);

/// The most open direction of a scan: the bearing (robot frame, rad: beam angle + mount
/// heading) of the beam whose range summed with half_window_beams neighbours on each side is
/// the longest (the first such beam); a beam with no return (or NaN) counts as range_max_m.
/// 0 when the scan has fewer than 2 half_window_beams + 1 beams.
double mostOpenBearing(const LaserScan& scan, int half_window_beams);

}  // namespace marblebot
