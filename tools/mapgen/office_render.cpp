// Rasterises an OfficePlan: free floor, room walls (each side with its own thickness, centred
// on its line), solid cores and outside blocks, doors cut back to free, obstacles, and the
// outer wall last so nothing opens it.
#include <opencv2/imgproc.hpp>

#include "grid_map.h"
#include "office_plan.h"

namespace marblebot::mapgen {
namespace {

void fill(cv::Mat& image, const PxBox& b, unsigned char value) {
  const cv::Rect rect = cv::Rect(b.x0, image.rows - b.y1, b.width(), b.height()) &
                        cv::Rect(0, 0, image.cols, image.rows);
  if (rect.area() > 0) image(rect).setTo(value);
}

// A round pillar inscribed in `b`: the pixels whose centres lie within the circle.
void fillRound(cv::Mat& image, const PxBox& b, unsigned char value) {
  const double cx = (b.x0 + b.x1) / 2.0;
  const double cy = (b.y0 + b.y1) / 2.0;
  const double r = b.width() / 2.0;
  for (int y = b.y0; y < b.y1; ++y) {
    for (int x = b.x0; x < b.x1; ++x) {
      const double dx = x + 0.5 - cx;
      const double dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r) fill(image, {x, y, x + 1, y + 1}, value);
    }
  }
}

// The wall on one side of a room: its line grown by half the thickness each way, and past the
// line's ends by as much, so corners close.
PxBox sideWall(const PxBox& l, Side side, int t) {
  const int h = t / 2;
  switch (side) {
    case Side::kSouth:
      return {l.x0 - h, l.y0 - h, l.x1 - h + t, l.y0 - h + t};
    case Side::kNorth:
      return {l.x0 - h, l.y1 - h, l.x1 - h + t, l.y1 - h + t};
    case Side::kWest:
      return {l.x0 - h, l.y0 - h, l.x0 - h + t, l.y1 - h + t};
    case Side::kEast:
      return {l.x1 - h, l.y0 - h, l.x1 - h + t, l.y1 - h + t};
  }
  return {};
}

void drawOuterWall(cv::Mat& image, const OfficePlan& plan) {
  const int t = plan.outer_wall_px;
  const int w = plan.width_px;
  const int h = plan.height_px;
  fill(image, {0, 0, w, t}, kWallPixel);
  fill(image, {0, h - t, w, h}, kWallPixel);
  fill(image, {0, 0, t, h}, kWallPixel);
  fill(image, {w - t, 0, w, h}, kWallPixel);
}

}  // namespace

cv::Mat renderOffice(const OfficePlan& plan) {
  cv::Mat image(plan.height_px, plan.width_px, CV_8UC1, cv::Scalar(kFreePixel));
  for (const OfficeRoom& room : plan.rooms) {
    for (int side = 0; side < 4; ++side) {
      fill(image, sideWall(room.lines, static_cast<Side>(side), room.wall_px[side]), kWallPixel);
    }
    if (room.kind != RoomKind::kRoom) fill(image, room.lines, kWallPixel);
  }
  for (const OfficeDoor& door : plan.doors) fill(image, door.cut, kFreePixel);
  for (const OfficeItem& item : plan.items) {
    if (item.round) {
      fillRound(image, item.box, kWallPixel);
    } else {
      fill(image, item.box, kWallPixel);
    }
  }
  drawOuterWall(image, plan);
  return image;
}

cv::Mat glassWalls(const OfficePlan& plan, const cv::Mat& image, double share, Rng& rng,
                   int& sides) {
  cv::Mat glass = cv::Mat::zeros(image.size(), CV_8UC1);
  sides = 0;
  for (const OfficeRoom& room : plan.rooms) {
    if (room.kind != RoomKind::kRoom) continue;
    for (int side = 0; side < 4; ++side) {
      if (!rng.chance(share)) continue;
      fill(glass, sideWall(room.lines, static_cast<Side>(side), room.wall_px[side]), 255);
      ++sides;
    }
  }
  for (const OfficeItem& item : plan.items) fill(glass, item.box, 0);
  const int t = plan.outer_wall_px, w = plan.width_px, h = plan.height_px;
  for (const PxBox& band :
       {PxBox{0, 0, w, t}, PxBox{0, h - t, w, h}, PxBox{0, 0, t, h}, PxBox{w - t, 0, w, h}})
    fill(glass, band, 0);
  glass.setTo(0, image != kWallPixel);
  return glass;
}

}  // namespace marblebot::mapgen
