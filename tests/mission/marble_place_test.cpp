// Whether a marble can stand near its mapped place (src/mission/marble_place.h, issue #19), on
// scans of a hand-made world cast by the map module's ray caster and exact disc hits
// (test_scans.h, not the code under test): a marble mapped a few decimetres off its place still
// fits, a small red cylinder beside the mapped place does not, from afar or from close by; a
// marble hidden behind a person and one whose grazing beams are mixed pixels still fit.
#include "marble_place.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_scans.h"

namespace marblebot::mission_detail {
namespace {

using test_scans::Disc;
using test_scans::scanOf;

constexpr double kSearchM = 0.5;  // config/robust.yaml's mission.see_through_search_m

// A room 10 x 10 m (the grid's border is its wall), 5 cm cells, origin (0, 0).
OccupancyGrid room() {
  return OccupancyGrid(200, 200, 0.05, {0.0, 0.0});
}

// The scanner of a robot at `robot` with the default lidar's mount (0.1 m ahead).
Pose2 scannerOf(const Pose2& robot) {
  return robot.compose(scanOf(room(), robot).mount);
}

bool noPlace(const LaserScan& scan, const Pose2& robot, Point2 mapped) {
  return noMarblePlaceFits(scan, scannerOf(robot), mapped, kSearchM, MarblePlaceOptions{});
}

// Beams through a disc, counted by angle alone: a beam whose bearing from the scanner is within
// asin(r / d) of the disc centre's passes through it (d: the centre's distance), and with the
// wall 6 m behind every one of them returns far beyond it.
TEST(MarblePlace, BeamsThroughADiscAreThoseWithinItsAngularHalfWidth) {
  const Pose2 robot{2.0, 5.0, 0.0};
  const LaserScan scan = scanOf(room(), robot);
  const Pose2 scanner = scannerOf(robot);
  const Point2 centre{scanner.x + 1.6, scanner.y + 1.2};  // 2 m away at atan2(1.2, 1.6)
  const double bearing = std::atan2(1.2, 1.6), half_width = std::asin(0.5 / 2.0);
  int expected = 0;
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)
    if (std::abs(normalizeAngle(scan.beamAngle(k) - bearing)) < half_width) ++expected;
  EXPECT_GE(expected, 20);  // 29 degrees at 1.36 degrees a beam
  EXPECT_EQ(beamsSeeingThrough(scan, scanner, centre, 0.5, 0.1), expected);
  // The same disc with a marble in it: the beams end on its surface, none beyond.
  const LaserScan with_marble = scanOf(room(), robot, {{centre, 0.5}});
  EXPECT_EQ(beamsSeeingThrough(with_marble, scanner, centre, 0.5, 0.1), 0);
  EXPECT_EQ(beamsSeeingThrough(scan, scanner, centre, 0.0, 0.1), 0);
}

// A marble 0.3-0.45 m from where the camera mapped it (a few sightings at range): some place
// within the search radius is not seen through, so it fits. Nothing at all there does not.
TEST(MarblePlace, AMarbleMappedOffItsPlaceFitsAndAnEmptyFloorDoesNot) {
  const Pose2 robot{2.0, 5.0, 0.0};
  const Point2 mapped{4.5, 5.0};
  for (const Point2 offset : {Point2{0.3, 0.0}, Point2{-0.3, 0.0}, Point2{0.0, 0.4},
                              Point2{0.3, -0.3}, Point2{0.0, 0.0}}) {
    const Disc marble{{mapped.x + offset.x, mapped.y + offset.y}, 0.5};
    EXPECT_FALSE(noPlace(scanOf(room(), robot, {marble}), robot, mapped))
        << offset.x << ", " << offset.y;
  }
  EXPECT_TRUE(noPlace(scanOf(room(), robot), robot, mapped));
  // Off: no search, no verdict.
  EXPECT_FALSE(noMarblePlaceFits(scanOf(room(), robot), scannerOf(robot), mapped, 0.0,
                                 MarblePlaceOptions{}));
}

// office_3 seed 4 of issue #19's runs: red cylinders of radius 0.15 and 0.22 m, mapped as marbles
// 0.35 and 0.68 m from their centres, the first when the robot was 0.64 m from the mapped place
// (a marble there would have overlapped the robot). Every place within 0.5 m of the mapped one
// has beams beside or through the cylinder passing through it.
TEST(MarblePlace, ASmallRedCylinderBesideTheMappedPlaceLeavesNoPlaceForAMarble) {
  const Pose2 far_robot{2.0, 5.0, 0.0};
  const Point2 mapped{4.5, 5.0};
  EXPECT_TRUE(noPlace(scanOf(room(), far_robot, {{{mapped.x + 0.25, mapped.y + 0.25}, 0.15}}),
                      far_robot, mapped));
  EXPECT_TRUE(noPlace(scanOf(room(), far_robot, {{{mapped.x + 0.2, mapped.y - 0.15}, 0.22}}),
                      far_robot, mapped));
  const Pose2 near_robot{3.9, 5.1, -0.3};  // scanner 0.5 m from the mapped place
  EXPECT_TRUE(noPlace(scanOf(room(), near_robot, {{{mapped.x + 0.3, mapped.y - 0.2}, 0.15}}),
                      near_robot, mapped));
}

// A marble mostly hidden behind a person (radius 0.3 m, 1 m in front of it): the beams that
// reach the marble end on it, the rest end on the person before they get there, so nothing says
// it is not there. Where the person hides, nothing can be ruled out.
TEST(MarblePlace, AMarbleHiddenBehindAPersonStillFits) {
  const Pose2 robot{2.0, 5.0, 0.0};
  const Point2 mapped{4.5, 5.0};
  const LaserScan scan = scanOf(room(), robot, {{mapped, 0.5}, {{mapped.x - 1.0, 5.05}, 0.3}});
  EXPECT_FALSE(noPlace(scan, robot, mapped));
  // The marble gone, the person hides where it stood too: still no verdict. With the person
  // a metre aside, the beams pass where the marble stood.
  EXPECT_FALSE(noPlace(scanOf(room(), robot, {{{mapped.x - 1.0, 5.05}, 0.3}}), robot, mapped));
  EXPECT_TRUE(noPlace(scanOf(room(), robot, {{{mapped.x - 1.0, 6.05}, 0.3}}), robot, mapped));
}

// Mixed pixels: the beams grazing a marble's rim (within 0.08 m of its edge) return from the
// wall behind it instead. The rim is left out of the disc, so the marble still fits; with no rim
// left out it does not.
TEST(MarblePlace, MixedPixelsAtAMarblesRimDoNotRuleItOut) {
  const Pose2 robot{2.0, 5.0, 0.0};
  const Point2 mapped{4.5, 5.0};
  const LaserScan clean = scanOf(room(), robot, {{mapped, 0.5}});
  const LaserScan open = scanOf(room(), robot);
  const Pose2 scanner = scannerOf(robot);
  LaserScan mixed = clean;
  const double d = distance({scanner.x, scanner.y}, mapped);
  int grazing = 0;
  for (std::size_t k = 0; k < mixed.ranges.size(); ++k) {
    const double across = d * std::sin(std::abs(normalizeAngle(mixed.beamAngle(k))));
    if (std::cos(mixed.beamAngle(k)) > 0.0 && across > 0.42 && across < 0.5) {
      mixed.ranges[k] = open.ranges[k];
      ++grazing;
    }
  }
  ASSERT_GE(grazing, 2);
  EXPECT_FALSE(noMarblePlaceFits(mixed, scanner, mapped, kSearchM, MarblePlaceOptions{}));
  MarblePlaceOptions no_rim;
  no_rim.edge_m = 0.0;
  EXPECT_TRUE(noMarblePlaceFits(mixed, scanner, mapped, 0.0001, no_rim));
  EXPECT_FALSE(noMarblePlaceFits(clean, scanner, mapped, 0.0001, no_rim));
}

}  // namespace
}  // namespace marblebot::mission_detail
