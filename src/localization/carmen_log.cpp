#include "marblebot/localization/carmen_log.h"

#include <charconv>
#include <cmath>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

// Shortest text that reads back as the same double.
void appendNumber(std::string& line, double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.push_back(' ');
  line.append(buffer, result.ptr);
}

}  // namespace

std::string carmenRobotLaserLine(const LaserScan& scan, const OdometryReading& odometry,
                                 const std::string& hostname) {
  const std::size_t n = scan.ranges.size();
  const double fov = n > 1 ? scan.angle_increment_rad * static_cast<double>(n - 1) : 0.0;
  std::string line = "ROBOTLASER1";
  appendNumber(line, 0);  // laser_type: 0, a generic planar scanner
  appendNumber(line, scan.angle_min_rad);
  appendNumber(line, fov);
  appendNumber(line, scan.angle_increment_rad);
  appendNumber(line, scan.range_max_m);
  appendNumber(line, 0.01);  // accuracy (m)
  appendNumber(line, 0);     // remission_mode: none
  appendNumber(line, static_cast<double>(n));
  for (const double r : scan.ranges) {
    if (std::isnan(r) || r <= 0.0)
      appendNumber(line, 0.0);
    else if (!std::isfinite(r) || r >= scan.range_max_m)
      appendNumber(line, scan.range_max_m);
    else
      appendNumber(line, r);
  }
  appendNumber(line, 0);  // num_remissions
  const Pose2 laser = odometry.pose.compose(scan.mount);
  for (const double v : {laser.x, laser.y, laser.theta, odometry.pose.x, odometry.pose.y,
                         odometry.pose.theta, odometry.speed_m_s, odometry.turn_rate_rad_s})
    appendNumber(line, v);
  for (int i = 0; i < 3; ++i) appendNumber(line, 0);  // forward/side safety, turn axis
  appendNumber(line, scan.stamp_s);
  line += " " + (hostname.empty() ? std::string("marblebot") : hostname);
  appendNumber(line, scan.stamp_s);
  return line;
}

void writeCarmenLog(std::ostream& out, const std::vector<CarmenScanRecord>& records,
                    const std::string& hostname) {
  out << "# CARMEN log written by marblebot: ROBOTLASER1 lines, odometry poses (odom frame)\n";
  for (const CarmenScanRecord& r : records)
    out << carmenRobotLaserLine(r.scan, r.odometry, hostname) << '\n';
  out.flush();
  if (!out) throw RunError("CARMEN log: writing failed");
}

}  // namespace marblebot
