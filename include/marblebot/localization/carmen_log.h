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
#include <ostream>
#include <string>
#include <vector>

#include "marblebot/core/sensors.h"

namespace marblebot {

/// One scan with the odometry reading of the same tick.
struct CarmenScanRecord {
  LaserScan scan;
  OdometryReading odometry;
};

/// One ROBOTLASER1 line (no newline). Metres, radians, seconds.
std::string carmenRobotLaserLine(const LaserScan& scan, const OdometryReading& odometry,
                                 const std::string& hostname = "marblebot");

/// A whole log: a comment header naming the format, then one ROBOTLASER1 line per record.
/// Throws RunError if the stream fails.
void writeCarmenLog(std::ostream& out, const std::vector<CarmenScanRecord>& records,
                    const std::string& hostname = "marblebot");

/// Reads the ROBOTLASER1 lines of a CARMEN log (other lines and # comments are skipped): the
/// scan (angle_min = start_angle, increment = angular_res, range_max = max_range, range_min 0,
/// mount = odometry^-1 * laser pose, stamp = timestamp) and the odometry (pose, tv, rv). Ranges
/// at or beyond max_range read as +inf (no return), as the writer meant them. Throws InputError
/// naming `source`, the line number and what is wrong.
std::vector<CarmenScanRecord> readCarmenLog(std::istream& in, const std::string& source);

}  // namespace marblebot
