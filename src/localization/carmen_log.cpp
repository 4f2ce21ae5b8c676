#include "marblebot/localization/carmen_log.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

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

// The fields of one log line after its keyword, read in order; InputError naming the line.
class LineFields {
 public:
  LineFields(std::istringstream& fields, std::string where)
      : fields_(fields), where_(std::move(where)) {}
  double number(const char* what) {
    std::string token;
    double value = 0.0;
    if (!(fields_ >> token)) throw InputError(where_ + ": the line ends before " + what);
    const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value))
      throw InputError(where_ + ": " + what + " '" + token + "' is not a finite number");
    return value;
  }
  std::size_t count(const char* what) {
    const double n = number(what);
    if (n < 0 || n > 100000 || n != std::floor(n))
      throw InputError(where_ + ": " + what + " " + std::to_string(n) + " is not in [0, 100000]");
    return static_cast<std::size_t>(n);
  }
  Pose2 pose(const char* x, const char* y, const char* theta) {
    const double px = number(x), py = number(y);
    return {px, py, number(theta)};
  }
  // The hostname and logger_timestamp that end every line, and nothing after them: fields left
  // over mean a count that does not match what follows it.
  void finish() {
    std::string host;
    if (!(fields_ >> host)) throw InputError(where_ + ": the line ends before the hostname");
    number("logger_timestamp");
    std::string extra;
    if (fields_ >> extra)
      throw InputError(where_ + ": fields left over after logger_timestamp ('" + extra +
                       "'): does the beam count match the ranges?");
  }
  const std::string& where() const { return where_; }

 private:
  std::istringstream& fields_;
  std::string where_;
};

void readRanges(LineFields& f, std::size_t n, LaserScan& scan) {
  for (std::size_t i = 0; i < n; ++i) {
    const double range = f.number("a range");
    scan.ranges.push_back(range >= scan.range_max_m ? HUGE_VAL : range);
  }
}

CarmenScanRecord parseRobotLaser(LineFields& f) {
  CarmenScanRecord r;
  f.number("laser_type");
  r.scan.angle_min_rad = f.number("start_angle");
  f.number("fov");
  r.scan.angle_increment_rad = f.number("angular_res");
  r.scan.range_max_m = f.number("max_range");
  f.number("accuracy");
  f.number("remission_mode");
  readRanges(f, f.count("the beam count"), r.scan);
  const std::size_t remissions = f.count("num_remissions");
  for (std::size_t i = 0; i < remissions; ++i) f.number("a remission");
  const Pose2 laser = f.pose("laser_x", "laser_y", "laser_theta");
  r.odometry.pose = f.pose("odom_x", "odom_y", "odom_theta");
  r.odometry.speed_m_s = f.number("tv");
  r.odometry.turn_rate_rad_s = f.number("rv");
  for (const char* what : {"forward_safety", "side_safety", "turn_axis"}) f.number(what);
  r.scan.stamp_s = r.odometry.stamp_s = f.number("timestamp");
  f.finish();
  r.scan.mount = r.odometry.pose.inverse().compose(laser);
  return r;
}

CarmenScanRecord parseFrontLaser(LineFields& f, const FlaserGeometry& g) {
  CarmenScanRecord r;
  const std::size_t n = f.count("num_readings");
  r.scan.range_max_m = g.max_range_m;
  r.scan.angle_min_rad = -0.5 * g.fov_rad;
  r.scan.angle_increment_rad = n > 1 ? g.fov_rad / static_cast<double>(n - 1) : 0.0;
  readRanges(f, n, r.scan);
  const Pose2 laser = f.pose("x", "y", "theta");
  r.odometry.pose = f.pose("odom_x", "odom_y", "odom_theta");
  r.scan.stamp_s = r.odometry.stamp_s = f.number("ipc_timestamp");
  f.finish();
  r.scan.mount = r.odometry.pose.inverse().compose(laser);
  return r;
}

Pose2 parseTruePos(LineFields& f) {
  const Pose2 truth = f.pose("true_x", "true_y", "true_theta");
  f.pose("odom_x", "odom_y", "odom_theta");
  f.number("ipc_timestamp");
  f.finish();
  return truth;
}

}  // namespace

std::vector<CarmenScanRecord> readCarmenLog(std::istream& in, const std::string& source,
                                            const FlaserGeometry& flaser) {
  std::vector<CarmenScanRecord> records;
  std::optional<Pose2> truth;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    std::string keyword;
    if (!(fields >> keyword)) continue;
    LineFields f(fields, source + ":" + std::to_string(number));
    if (keyword == "TRUEPOS") {
      truth = parseTruePos(f);
    } else if (keyword == "ROBOTLASER1" || keyword == "FLASER") {
      records.push_back(keyword == "FLASER" ? parseFrontLaser(f, flaser) : parseRobotLaser(f));
      records.back().truth = truth;
    }
  }
  if (in.bad()) throw InputError(source + ": reading failed");
  return records;
}

}  // namespace marblebot
