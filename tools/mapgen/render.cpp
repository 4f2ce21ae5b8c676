#include "render.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace marblebot::mapgen {
namespace {

// The one place where metres become pixels. Pixel edges sit at multiples of kResolution, so
// a Box maps to whole pixels; image row 0 is the top (largest y).
class Canvas {
 public:
  Canvas(double width_m, double height_m)
      : image_(pixels(height_m), pixels(width_m), CV_8UC1, cv::Scalar(kFreeValue)) {}

  cv::Mat& image() { return image_; }

  void fillBox(const Box& box, unsigned char value) {
    const cv::Rect rect = toPixels(box) & cv::Rect(0, 0, image_.cols, image_.rows);
    if (rect.area() > 0) {
      cv::rectangle(image_, rect, cv::Scalar(value), cv::FILLED, cv::LINE_8);
    }
  }

  void fillPolygon(const std::vector<Point>& corners, unsigned char value) {
    std::vector<cv::Point> pts;
    pts.reserve(corners.size());
    for (const Point& p : corners) pts.push_back(toPixelEdge(p));
    cv::fillPoly(image_, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(value), cv::LINE_8);
  }

  void fillCircle(const Point& centre, double radius_m, unsigned char value) {
    // The pixel whose square contains the centre; radius rounded to whole pixels.
    const cv::Point c(static_cast<int>(std::floor(centre.x / kResolution)),
                      image_.rows - 1 - static_cast<int>(std::floor(centre.y / kResolution)));
    cv::circle(image_, c, pixels(radius_m), cv::Scalar(value), cv::FILLED, cv::LINE_8);
  }

 private:
  static int pixels(double metres) { return static_cast<int>(std::lround(metres / kResolution)); }

  // Pixel edge coordinates (column, row) of a world point.
  cv::Point toPixelEdge(const Point& p) const {
    return cv::Point(pixels(p.x), image_.rows - pixels(p.y));
  }

  cv::Rect toPixels(const Box& box) const {
    const cv::Point top_left = toPixelEdge({box.x0, box.y1});
    const cv::Point bottom_right = toPixelEdge({box.x1, box.y0});  // exclusive
    return cv::Rect(top_left, bottom_right);
  }

  cv::Mat image_;
};

// The rectangle a wall occupies: its centre line grown by half a thickness on every side.
Box wallBox(const Wall& wall) {
  const double half = kWallThickness / 2;
  return Box{std::min(wall.from.x, wall.to.x) - half, std::min(wall.from.y, wall.to.y) - half,
             std::max(wall.from.x, wall.to.x) + half, std::max(wall.from.y, wall.to.y) + half};
}

// The rectangle cleared by a door: exactly the wall's thickness across, `width` along it.
Box doorBox(const Door& door) {
  const double half_t = kWallThickness / 2;
  const double half_w = door.width / 2;
  const Point& c = door.centre;
  if (door.vertical_wall) return Box{c.x - half_t, c.y - half_w, c.x + half_t, c.y + half_w};
  return Box{c.x - half_w, c.y - half_t, c.x + half_w, c.y + half_t};
}

void drawWall(Canvas& canvas, const Wall& wall) {
  canvas.fillBox(wallBox(wall), kWallValue);
}

void drawWallRect(Canvas& canvas, const Box& b) {
  drawWall(canvas, Wall{{b.x0, b.y0}, {b.x1, b.y0}});
  drawWall(canvas, Wall{{b.x0, b.y1}, {b.x1, b.y1}});
  drawWall(canvas, Wall{{b.x0, b.y0}, {b.x0, b.y1}});
  drawWall(canvas, Wall{{b.x1, b.y0}, {b.x1, b.y1}});
}

// The outer wall: a kWallThickness frame on the inside of the image border.
void drawBorder(Canvas& canvas, double width, double height) {
  const double t = kWallThickness;
  canvas.fillBox(Box{0, 0, width, t}, kWallValue);
  canvas.fillBox(Box{0, height - t, width, height}, kWallValue);
  canvas.fillBox(Box{0, 0, t, height}, kWallValue);
  canvas.fillBox(Box{width - t, 0, width, height}, kWallValue);
}

void cutDoor(Canvas& canvas, const Door& door) {
  canvas.fillBox(doorBox(door), kFreeValue);
}

void drawChamfer(Canvas& canvas, const Chamfer& c) {
  const Point& p = c.corner;
  canvas.fillPolygon({p, {p.x + c.leg_x, p.y}, {p.x, p.y + c.leg_y}}, kWallValue);
}

}  // namespace

cv::Mat renderMap(const MapSpec& spec) {
  Canvas canvas(spec.width, spec.height);
  drawBorder(canvas, spec.width, spec.height);
  for (const Box& solid : spec.solids) canvas.fillBox(solid, kWallValue);
  for (const Room& room : spec.rooms) drawWallRect(canvas, room.walls);
  for (const Wall& wall : spec.walls) drawWall(canvas, wall);
  for (const Door& door : spec.doors) cutDoor(canvas, door);
  for (const Chamfer& chamfer : spec.chamfers) drawChamfer(canvas, chamfer);
  for (const Box& block : spec.blocks) canvas.fillBox(block, kWallValue);
  for (const RoundPillar& pillar : spec.round_pillars) {
    canvas.fillCircle(pillar.centre, pillar.radius, kWallValue);
  }
  // The border goes last as well, so nothing above can open the outer wall.
  drawBorder(canvas, spec.width, spec.height);
  return canvas.image();
}

}  // namespace marblebot::mapgen
