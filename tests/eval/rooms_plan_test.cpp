// rooms: the plan of a fixture map chains its legs from the start through the route's nodes,
// one leg per node; failed legs are counted; the report's text says so.
#include "marblebot/eval/rooms_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

std::string mapPath(const std::string& name) {
  return std::string(MARBLEBOT_SOURCE_DIR) + "/maps/fixtures/" + name;
}

TEST(RoomsPlan, LegsFollowTheRouteFromTheStart) {
  const Config config = loadConfig("");
  const LoadedMap map = loadMap(mapPath("maze.yaml"));
  const RoomsPlan plan =
      planRooms(map, config, std::nullopt, RouteStrategy::kGreedy, PlannerKind::kStraight);
  ASSERT_FALSE(plan.route.order.empty());
  ASSERT_EQ(plan.legs.size(), plan.route.order.size());
  EXPECT_EQ(plan.legs.front().from, -1);
  for (std::size_t k = 0; k < plan.legs.size(); ++k) {
    EXPECT_EQ(plan.legs[k].to, plan.route.order[k]);
    if (k > 0) {
      EXPECT_EQ(plan.legs[k].from, plan.route.order[k - 1]);
    }
  }
  int failed = 0;
  for (const RoomsLeg& leg : plan.legs) failed += leg.plan.status != PlanStatus::kOk;
  EXPECT_EQ(plan.failedLegs(), failed);
  const std::string text = roomsReportText("maze", plan, PlannerKind::kStraight);
  EXPECT_THAT(
      text, ::testing::HasSubstr(std::to_string(plan.legs.size() - failed) + "/" +
                                 std::to_string(plan.legs.size()) + " legs straight and clear\n"));
}

TEST(RoomsPlan, FailedLegsCounted) {
  RoomsPlan plan;
  plan.legs.resize(3);
  plan.legs[0].plan.status = PlanStatus::kOk;
  plan.legs[1].plan.status = PlanStatus::kStraightBlocked;
  plan.legs[2].plan.status = PlanStatus::kOk;
  EXPECT_EQ(plan.failedLegs(), 1);
}

TEST(RoomsPlan, StartInsideAWallIsRefused) {
  const Config config = loadConfig("");
  const LoadedMap map = loadMap(mapPath("maze.yaml"));
  EXPECT_THROW(planRooms(map, config, Pose2{-100.0, -100.0, 0.0}, RouteStrategy::kTsp,
                         PlannerKind::kStraight),
               InputError);
}

}  // namespace
}  // namespace marblebot::eval
