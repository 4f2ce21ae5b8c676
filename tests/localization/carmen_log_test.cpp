// ROBOTLASER1 lines: field order and values as MRPT's carmen2rawlog reads them
// (/work/shared/DEPENDENCIES.md), checked field by field against hand-written values.
#include "marblebot/localization/carmen_log.h"

#include "marblebot/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace marblebot {
namespace {

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

TEST(CarmenLog, RobotLaserLineFields) {
  LaserScan scan;
  scan.stamp_s = 12.5;
  scan.angle_min_rad = -1.5;
  scan.angle_increment_rad = 1.5;
  scan.range_min_m = 0.08;
  scan.range_max_m = 10.0;
  scan.mount = {0.1, 0.0, 0.0};
  scan.ranges = {2.5, std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::quiet_NaN()};
  OdometryReading odom;
  odom.pose = {1.0, 2.0, kPi / 2};
  odom.speed_m_s = 0.5;
  odom.turn_rate_rad_s = -0.25;
  const std::vector<std::string> t = tokens(carmenRobotLaserLine(scan, odom, "host"));
  ASSERT_EQ(t.size(), 9u + 3u + 1u + 6u + 2u + 3u + 3u);
  EXPECT_EQ(t[0], "ROBOTLASER1");
  EXPECT_DOUBLE_EQ(std::stod(t[2]), -1.5);  // start angle
  EXPECT_DOUBLE_EQ(std::stod(t[3]), 3.0);   // fov = increment * (N - 1)
  EXPECT_DOUBLE_EQ(std::stod(t[4]), 1.5);
  EXPECT_DOUBLE_EQ(std::stod(t[5]), 10.0);
  EXPECT_EQ(t[8], "3");
  EXPECT_DOUBLE_EQ(std::stod(t[9]), 2.5);
  EXPECT_DOUBLE_EQ(std::stod(t[10]), 10.0);  // no return -> max range (invalid to readers)
  EXPECT_DOUBLE_EQ(std::stod(t[11]), 0.0);   // NaN -> 0 (invalid)
  EXPECT_EQ(t[12], "0");                     // no remissions
  // Laser pose: odometry (1, 2, pi/2) with the scanner 0.1 m ahead -> (1, 2.1, pi/2).
  EXPECT_NEAR(std::stod(t[13]), 1.0, 1e-12);
  EXPECT_NEAR(std::stod(t[14]), 2.1, 1e-12);
  EXPECT_NEAR(std::stod(t[15]), kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(std::stod(t[16]), 1.0);
  EXPECT_DOUBLE_EQ(std::stod(t[17]), 2.0);
  EXPECT_DOUBLE_EQ(std::stod(t[19]), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(t[20]), -0.25);
  EXPECT_DOUBLE_EQ(std::stod(t[24]), 12.5);
  EXPECT_EQ(t[25], "host");
  EXPECT_DOUBLE_EQ(std::stod(t[26]), 12.5);
}

TEST(CarmenLog, WholeLogHasOneLinePerRecord) {
  CarmenScanRecord record;
  record.scan.ranges = {1.0, 2.0};
  record.scan.range_max_m = 5.0;
  std::ostringstream out;
  writeCarmenLog(out, {record, record, record});
  std::istringstream in(out.str());
  int lines = 0, laser_lines = 0;
  for (std::string line; std::getline(in, line); ++lines)
    if (line.rfind("ROBOTLASER1 ", 0) == 0) ++laser_lines;
  EXPECT_EQ(laser_lines, 3);
  EXPECT_EQ(lines, 4);  // plus the comment header
}

TEST(CarmenLog, ReadsBackWhatItWrote) {
  CarmenScanRecord record;
  record.scan.ranges = {1.25, std::numeric_limits<double>::infinity(), 3.5};
  record.scan.angle_min_rad = -1.0;
  record.scan.angle_increment_rad = 0.75;
  record.scan.range_max_m = 10.0;
  record.scan.mount = {0.1, 0.0, 0.0};
  record.scan.stamp_s = 4.5;
  record.odometry.pose = {1.0, 2.0, 0.3};
  record.odometry.speed_m_s = 0.5;
  record.odometry.turn_rate_rad_s = -0.25;
  std::ostringstream out;
  writeCarmenLog(out, {record, record});
  std::istringstream in(out.str());
  const std::vector<CarmenScanRecord> back = readCarmenLog(in, "log");
  ASSERT_EQ(back.size(), 2u);
  const CarmenScanRecord& r = back[1];
  ASSERT_EQ(r.scan.ranges.size(), 3u);
  EXPECT_EQ(r.scan.ranges[0], 1.25);
  EXPECT_TRUE(std::isinf(r.scan.ranges[1]));  // no return, written as max_range
  EXPECT_EQ(r.scan.ranges[2], 3.5);
  EXPECT_EQ(r.scan.angle_min_rad, -1.0);
  EXPECT_EQ(r.scan.angle_increment_rad, 0.75);
  EXPECT_EQ(r.scan.range_max_m, 10.0);
  EXPECT_NEAR(r.scan.mount.x, 0.1, 1e-12);
  EXPECT_NEAR(r.scan.mount.y, 0.0, 1e-12);
  EXPECT_NEAR(r.scan.mount.theta, 0.0, 1e-12);
  EXPECT_EQ(r.odometry.pose.x, 1.0);
  EXPECT_EQ(r.odometry.pose.theta, 0.3);
  EXPECT_EQ(r.odometry.speed_m_s, 0.5);
  EXPECT_EQ(r.odometry.turn_rate_rad_s, -0.25);
  EXPECT_EQ(r.scan.stamp_s, 4.5);
}

TEST(CarmenLog, ABrokenLineIsAnInputErrorNamingIt) {
  std::istringstream truncated("# header\nROBOTLASER1 0 -1 2 1 10 0.01 0 3 1 2\n");
  try {
    readCarmenLog(truncated, "run.carmen");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.carmen:2"), std::string::npos) << e.what();
  }
  std::istringstream word("ROBOTLASER1 0 -1 2 1 ten 0.01 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n");
  EXPECT_THROW(readCarmenLog(word, "log"), InputError);
}

// Errors name the line: a count that does not match the ranges after it (fields left over), and
// a field that is not a finite number (a writer's NaN).
TEST(CarmenLog, AWrongCountOrANanNamesTheLine) {
  const auto message = [](const std::string& log) {
    std::istringstream in(log);
    try {
      readCarmenLog(in, "x.log");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // 2 beams declared, 3 given: the fields after them are read one place late.
  const std::string count =
      "ROBOTLASER1 0 -1 2 1 10 0.01 0 2 2.5 2.5 2.5 0 0 0 0 0 0 0 0 0 0 0 0 5 h 5";
  EXPECT_NE(message("#\n" + count + "\n").find("x.log:2: "), std::string::npos) << message(count);
  const std::string extra =
      "ROBOTLASER1 0 -1 2 1 10 0.01 0 2 2.5 2.5 0 0 0 0 0 0 0 0 0 0 0 0 5 h 5 7";
  EXPECT_NE(message(extra).find("x.log:1: fields left over"), std::string::npos) << message(extra);
  const std::string nan = "ROBOTLASER1 0 -1 2 1 10 0.01 0 2 1 nan 0 0 0 0 0 0 0 0 0 0 0 0 5 h 5";
  EXPECT_NE(message(nan).find("x.log:1: a range 'nan' is not a finite number"), std::string::npos)
      << message(nan);
  EXPECT_NE(message("FLASER 3 1 2\n").find("x.log:1: the line ends before a range"),
            std::string::npos);
}

// FLASER (the classic datasets' front laser): n beams from -fov/2 to +fov/2, ends included, the
// scanner mount from the laser pose and the odometry pose; TRUEPOS gives the scans after it their
// reference pose. Hand-computed: 181 beams over 180 deg are 1 deg apart from -90 deg; laser pose
// (1.1, 2, 0) with odometry (1, 2, 0) is a mount 0.1 m ahead.
TEST(CarmenLog, FrontLaserAndTruePosLines) {
  std::string flaser = "FLASER 181";
  for (int i = 0; i < 181; ++i) flaser += i == 90 ? " 90" : " 2.5";
  flaser += " 1.1 2 0 1 2 0 12.5 host 12.5";
  std::istringstream in("TRUEPOS 5 6 0.5 1 2 0 12.4 host 12.4\n" + flaser + "\n");
  const std::vector<CarmenScanRecord> records = readCarmenLog(in, "x.log", {kPi, 80.0});
  ASSERT_EQ(records.size(), 1u);
  const CarmenScanRecord& r = records[0];
  EXPECT_DOUBLE_EQ(r.scan.angle_min_rad, -kPi / 2);
  EXPECT_DOUBLE_EQ(r.scan.angle_increment_rad, kPi / 180);
  ASSERT_EQ(r.scan.ranges.size(), 181u);
  EXPECT_EQ(r.scan.ranges[0], 2.5);
  EXPECT_TRUE(std::isinf(r.scan.ranges[90])) << "90 m is beyond the 80 m range: no return";
  EXPECT_NEAR(r.scan.mount.x, 0.1, 1e-12);
  EXPECT_NEAR(r.scan.mount.y, 0.0, 1e-12);
  EXPECT_EQ(r.odometry.pose.x, 1.0);
  EXPECT_EQ(r.scan.stamp_s, 12.5);
  ASSERT_TRUE(r.truth.has_value());
  EXPECT_EQ(r.truth->x, 5.0);
  EXPECT_EQ(r.truth->theta, 0.5);
}

}  // namespace
}  // namespace marblebot
