#pragma once
// CARMEN logs (ROBOTLASER1 lines), written so other localization tools (e.g. MRPT's
// carmen2rawlog + pf-localization) can replay a marblebot run. Format as MRPT 2.5.8 reads it
// (/work/shared/DEPENDENCIES.md, "Interchange formats"):
//   ROBOTLASER1 <laser_type> <start_angle> <fov> <angular_res> <max_range> <accuracy>
//   <remission_mode> <N> r1..rN <num_remissions=0> <laser_x> <laser_y> <laser_theta>
//   <odom_x> <odom_y> <odom_theta> <tv> <rv> <forward_safety> <side_safety> <turn_axis>
//   <timestamp> <hostname> <logger_timestamp>
// Poses are the (noisy) wheel odometry in the odometry frame, never the truth; the laser pose
// is the odometry pose composed with the scanner mount. A beam with no return (+inf) or a
// range at or beyond range_max is written as range_max, which readers take as invalid; NaN and
// non-positive ranges are written as 0 (also invalid).
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "marblebot/core/sensors.h"

namespace marblebot {

/// One scan with the odometry reading of the same tick.
struct CarmenScanRecord {
  LaserScan scan;
  OdometryReading odometry;
  /// The reference pose (map frame) of the log's last TRUEPOS line before the scan, if any.
  std::optional<Pose2> truth;
};

/// How the old-style FLASER lines (no scanner geometry of their own) are read: their beams
/// span `fov_rad` from -fov/2 to +fov/2, ends included (CARMEN's front laser: 180 deg), and
/// ranges at or beyond `max_range_m` are no return.
struct FlaserGeometry {
  double fov_rad = 3.14159265358979323846;
  double max_range_m = 80.0;
};

/// One ROBOTLASER1 line (no newline). Metres, radians, seconds.
std::string carmenRobotLaserLine(const LaserScan& scan, const OdometryReading& odometry,
                                 const std::string& hostname = "marblebot");

/// A whole log: a comment header naming the format, then one ROBOTLASER1 line per record.
/// Throws RunError if the stream fails.
void writeCarmenLog(std::ostream& out, const std::vector<CarmenScanRecord>& records,
                    const std::string& hostname = "marblebot");

/// Reads the scans of a CARMEN log, as the classic public 2D datasets and marblebot write them
/// (other lines and # comments are skipped):
/// - ROBOTLASER1: the scan (angle_min = start_angle, increment = angular_res, range_max =
///   max_range, range_min 0, mount = odometry^-1 * laser pose, stamp = timestamp) and the
///   odometry (pose, tv, rv);
/// - FLASER num r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp: the
///   same, with the beam geometry of `flaser` and no speeds;
/// - TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta timestamp host logger_timestamp:
///   the reference pose of the scans that follow it.
/// Ranges at or beyond max_range read as +inf (no return), as the writers meant them. A field
/// that is not a finite number, a line that ends early or has fields left over (a beam count
/// that does not match the ranges) throws InputError naming `source`, the line number and what
/// is wrong.
std::vector<CarmenScanRecord> readCarmenLog(std::istream& in, const std::string& source,
                                            const FlaserGeometry& flaser = {});

}  // namespace marblebot
