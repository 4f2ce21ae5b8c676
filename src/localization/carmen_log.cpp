#include "marblebot/localization/carmen_log.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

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

namespace {

// One ROBOTLASER1 line's fields after the keyword; InputError naming the line otherwise.
CarmenScanRecord parseRobotLaser(std::istringstream& fields, const std::string& where) {
  auto number = [&](const char* what) {
    std::string token;
    double value = 0.0;
    if (!(fields >> token)) throw InputError(where + ": the line ends before " + what);
    const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || ptr != token.data() + token.size())
      throw InputError(where + ": " + what + " '" + token + "' is not a number");
    return value;
  };
  CarmenScanRecord r;
  number("laser_type");
  r.scan.angle_min_rad = number("start_angle");
  number("fov");
  r.scan.angle_increment_rad = number("angular_res");
  r.scan.range_max_m = number("max_range");
  number("accuracy");
  number("remission_mode");
  const double n = number("the beam count");
  if (n < 0 || n > 100000 || n != std::floor(n))
    throw InputError(where + ": beam count " + std::to_string(n) + " is not in [0, 100000]");
  for (int i = 0; i < static_cast<int>(n); ++i) {
    const double range = number("a range");
    r.scan.ranges.push_back(range >= r.scan.range_max_m ? HUGE_VAL : range);
  }
  const double remissions = number("num_remissions");
  for (int i = 0; i < static_cast<int>(remissions); ++i) number("a remission");
  const Pose2 laser{number("laser_x"), number("laser_y"), number("laser_theta")};
  r.odometry.pose = {number("odom_x"), number("odom_y"), number("odom_theta")};
  r.odometry.speed_m_s = number("tv");
  r.odometry.turn_rate_rad_s = number("rv");
  for (const char* what : {"forward_safety", "side_safety", "turn_axis"}) number(what);
  r.scan.stamp_s = r.odometry.stamp_s = number("timestamp");
  r.scan.mount = r.odometry.pose.inverse().compose(laser);
  return r;
}

}  // namespace

std::vector<CarmenScanRecord> readCarmenLog(std::istream& in, const std::string& source) {
  std::vector<CarmenScanRecord> records;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    std::string keyword;
    if (!(fields >> keyword) || keyword != "ROBOTLASER1") continue;
    records.push_back(parseRobotLaser(fields, source + ":" + std::to_string(number)));
  }
  return records;
}

}  // namespace marblebot
