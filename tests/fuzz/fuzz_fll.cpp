// libFuzzer target: the avoidance rule base loader (FuzzyAvoidance on an FLL file, fuzzylite's
// FllImporter inside) and one decision on a fixed scan, as `marblebot wander` does.
#include <cmath>

#include "fuzz_input.h"
#include "marblebot/avoidance/fuzzy_avoidance.h"
#include "marblebot/core/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  marblebot::Config config;
  config.avoidance.rules_file = marblebot::fuzz::writeScratch("rules.fll", bytes);
  marblebot::fuzz::expectInputErrorAtMost([&] {
    marblebot::FuzzyAvoidance avoidance(config.avoidance, config.robot);
    marblebot::LaserScan scan;  // a wall 1 m ahead, open elsewhere
    scan.angle_min_rad = -2.0;
    scan.angle_increment_rad = 0.05;
    scan.range_max_m = 10.0;
    for (int i = 0; i < 81; ++i) scan.ranges.push_back(std::abs(i - 40) < 8 ? 1.0 : 8.0);
    (void)avoidance.decide(scan, 0.3);
  });
  return 0;
}
