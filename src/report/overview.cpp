// overview.png: the run at a glance.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <cstring>

#include "canvas.h"
#include "marblebot/core/error.h"
#include "marblebot/report/run_report.h"

namespace marblebot {
namespace {

using report_detail::Canvas;

// Colours (BGR).
const cv::Scalar kTruePath(200, 90, 20);      // blue
const cv::Scalar kEstimatePath(0, 140, 255);  // orange
const cv::Scalar kMarble(60, 170, 40);        // green
const cv::Scalar kMapped(200, 40, 200);       // magenta
const cv::Scalar kCollision(0, 0, 230);       // red
const cv::Scalar kText(30, 30, 30);
const cv::Scalar kRoom(215, 200, 170);   // light blue-grey outlines
const cv::Scalar kRoute(150, 150, 150);  // grey
const cv::Scalar kVisited(40, 120, 40);  // dark green
const cv::Scalar kSkipped(0, 0, 170);    // dark red
const cv::Scalar kPerson(140, 110, 90);  // blue-grey

void drawPath(Canvas& canvas, const std::vector<TrajectorySample>& samples, bool estimate,
              const cv::Scalar& colour) {
  std::vector<cv::Point> points;
  points.reserve(samples.size());
  for (const auto& s : samples) {
    const Pose2& p = estimate ? s.estimate : s.truth;
    points.push_back(canvas.toPixel({p.x, p.y}));
  }
  if (points.size() >= 2) cv::polylines(canvas.image(), points, false, colour, 1, cv::LINE_AA);
}

void drawPixelPath(Canvas& canvas, const std::vector<std::pair<int, int>>& pixels,
                   const cv::Scalar& colour) {
  std::vector<cv::Point> points;
  points.reserve(pixels.size());
  for (const auto& [x, y] : pixels) points.emplace_back(x, y);
  if (points.size() >= 2) cv::polylines(canvas.image(), points, false, colour, 1, cv::LINE_AA);
}

void drawMarbles(Canvas& canvas, const std::vector<MarbleRecord>& marbles, double radius_m) {
  const int radius = canvas.metresToPixels(radius_m);
  for (const auto& m : marbles) {
    const cv::Point p = canvas.toPixel(m.truth);
    cv::circle(canvas.image(), p, radius, kMarble, m.collected ? cv::FILLED : 2, cv::LINE_AA);
    if (m.mapped) {
      const cv::Point q = canvas.toPixel(m.mapped_position);
      cv::drawMarker(canvas.image(), q, kMapped, cv::MARKER_CROSS, 2 * radius + 4, 2);
    }
  }
}

void drawFalseMarbles(Canvas& canvas, const std::vector<Point2>& marbles, double radius_m) {
  const int size = 2 * canvas.metresToPixels(radius_m) + 4;
  for (const Point2& p : marbles)
    cv::drawMarker(canvas.image(), canvas.toPixel(p), kMapped, cv::MARKER_TILTED_CROSS, size, 1);
}

void drawRooms(Canvas& canvas, const std::vector<std::vector<Point2>>& outlines) {
  for (const auto& outline : outlines) {
    std::vector<cv::Point> points;
    for (const Point2& p : outline) points.push_back(canvas.toPixel(p));
    if (points.size() >= 3) cv::polylines(canvas.image(), points, true, kRoom, 1, cv::LINE_AA);
  }
}

void drawRoute(Canvas& canvas, const std::vector<Point2>& route) {
  std::vector<cv::Point> points;
  for (const Point2& p : route) points.push_back(canvas.toPixel(p));
  if (points.size() >= 2) cv::polylines(canvas.image(), points, false, kRoute, 1, cv::LINE_8);
}

void drawNodes(Canvas& canvas, const std::vector<Point2>& nodes, const cv::Scalar& colour,
               int marker) {
  for (const Point2& p : nodes)
    cv::drawMarker(canvas.image(), canvas.toPixel(p), colour, marker, 9, 2);
}

void drawCollisions(Canvas& canvas, const std::vector<Point2>& collisions) {
  for (const Point2& c : collisions)
    cv::drawMarker(canvas.image(), canvas.toPixel(c), kCollision, cv::MARKER_TILTED_CROSS, 14, 2);
}

void drawPeople(Canvas& canvas, const std::vector<Point2>& people, double radius_m) {
  for (const Point2& p : people)
    cv::circle(canvas.image(), canvas.toPixel(p), canvas.metresToPixels(radius_m) + 1, kPerson,
               cv::FILLED, cv::LINE_AA);
}

void drawRobot(Canvas& canvas, const Pose2& pose, double radius_m, const cv::Scalar& colour) {
  const cv::Point centre = canvas.toPixel({pose.x, pose.y});
  const int radius = canvas.metresToPixels(radius_m) + 2;
  cv::circle(canvas.image(), centre, radius, colour, 2, cv::LINE_AA);
  const cv::Point nose = canvas.toPixel(
      {pose.x + 2 * radius_m * std::cos(pose.theta), pose.y + 2 * radius_m * std::sin(pose.theta)});
  cv::line(canvas.image(), centre, nose, colour, 2, cv::LINE_AA);
}

void drawLegend(cv::Mat& image, const std::string& title, bool with_people) {
  struct Entry {
    const char* label;
    cv::Scalar colour;
  };
  std::vector<Entry> entries = {{"true path", kTruePath},
                                {"estimated path", kEstimatePath},
                                {"marble (filled: collected)", kMarble},
                                {"mapped marble (x: matches none)", kMapped},
                                {"room cells / route", kRoom},
                                {"node visited (+) / skipped (x)", kVisited},
                                {"collision", kCollision}};
  if (with_people) entries.push_back({"person at the end", kPerson});
  const double font = image.cols >= 800 ? 0.55 : 0.4;
  const int line = image.cols >= 800 ? 20 : 15;
  // A light panel behind the legend so it reads over walls too.
  int baseline = 0;
  const int title_width =
      cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width;
  const cv::Rect panel(0, 0, std::min(image.cols, std::max(title_width, 10 * line) + 16),
                       std::min(image.rows, line * (static_cast<int>(entries.size()) + 2)));
  cv::Mat region = image(panel);
  cv::addWeighted(region, 0.25, cv::Mat(region.size(), region.type(), cv::Scalar(255, 255, 255)),
                  0.75, 0.0, region);
  int y = line;
  cv::putText(image, title, {8, y}, cv::FONT_HERSHEY_SIMPLEX, font, kText, 1, cv::LINE_AA);
  for (const auto& e : entries) {
    y += line;
    cv::rectangle(image, {8, y - line / 2}, {22, y + 2 - line / 2 + 6}, e.colour, cv::FILLED);
    cv::putText(image, e.label, {28, y + 3}, cv::FONT_HERSHEY_SIMPLEX, font, kText, 1, cv::LINE_AA);
  }
}

}  // namespace

// A step of more than this many pixels is kept as an escape byte and the absolute point.
constexpr int kMaxSmallStep = 127;
constexpr std::int8_t kEscape = -128;

void OverviewPath::Steps::add(int px, int py, bool first) {
  const int dx = px - x, dy = py - y;
  x = px;
  y = py;
  if (!first && std::abs(dx) <= kMaxSmallStep && std::abs(dy) <= kMaxSmallStep) {
    steps.push_back(static_cast<std::int8_t>(dx));
    steps.push_back(static_cast<std::int8_t>(dy));
    return;
  }
  steps.push_back(kEscape);
  for (const std::int32_t v : {static_cast<std::int32_t>(px), static_cast<std::int32_t>(py)}) {
    const auto* bytes = reinterpret_cast<const std::int8_t*>(&v);
    steps.insert(steps.end(), bytes, bytes + sizeof v);
  }
}

std::vector<std::pair<int, int>> OverviewPath::Steps::decode() const {
  std::vector<std::pair<int, int>> points;
  int px = 0, py = 0;
  for (std::size_t i = 0; i < steps.size();) {
    if (steps[i] == kEscape) {
      std::int32_t v[2];
      std::memcpy(v, &steps[i + 1], sizeof v);
      px = v[0];
      py = v[1];
      i += 1 + sizeof v;
    } else {
      px += steps[i];
      py += steps[i + 1];
      i += 2;
    }
    points.emplace_back(px, py);
  }
  return points;
}

OverviewPath::OverviewPath(const OccupancyGrid& grid, int max_px)
    : grid_(&grid), scale_(Canvas::scaleFor(grid, max_px)) {}

void OverviewPath::add(const TrajectorySample& sample) {
  const cv::Point t = Canvas::pixelOf(*grid_, scale_, 0, {sample.truth.x, sample.truth.y});
  const cv::Point e = Canvas::pixelOf(*grid_, scale_, 0, {sample.estimate.x, sample.estimate.y});
  truth_.add(t.x, t.y, count_ == 0);
  estimate_.add(e.x, e.y, count_ == 0);
  if (!first_) first_ = sample;
  last_ = sample;
  ++count_;
}

std::vector<std::pair<int, int>> OverviewPath::pixels(bool estimate) const {
  return (estimate ? estimate_ : truth_).decode();
}

namespace {

// The map's cells, recoloured where the world differs (see OverviewContent::world_grid) and
// where its walls are glass.
void drawWorldDifferences(Canvas& canvas, const OccupancyGrid& map, const OccupancyGrid& world,
                          const GlassMask* glass) {
  if (world.cols() != map.cols() || world.rows() != map.rows()) return;
  cv::Mat cells = Canvas::greyCells(map);
  for (int r = 0; r < map.rows(); ++r)
    for (int c = 0; c < map.cols(); ++c) {
      const bool map_wall = !map.isFree({c, r}), world_wall = !world.isFree({c, r});
      if (world_wall && !map_wall) cells.at<cv::Vec3b>(r, c) = {0, 170, 170};          // olive
      if (map_wall && !world_wall) cells.at<cv::Vec3b>(r, c) = {240, 210, 170};        // pale blue
      if (glass && glass->isGlass({c, r})) cells.at<cv::Vec3b>(r, c) = {230, 200, 0};  // cyan
    }
  canvas.drawMap(cells, cv::INTER_AREA);
}

}  // namespace

void writeOverviewPng(const OverviewContent& content, int max_px, const std::string& png_path) {
  MB_ASSERT(
      content.grid && (content.trajectory || content.path) && content.marbles && content.collisions,
      "overview content incomplete");
  Canvas canvas(*content.grid, max_px);
  if (content.world_grid)
    drawWorldDifferences(canvas, *content.grid, *content.world_grid, content.glass);
  if (content.room_outlines) drawRooms(canvas, *content.room_outlines);
  if (content.route) drawRoute(canvas, *content.route);
  if (content.visited_nodes) drawNodes(canvas, *content.visited_nodes, kVisited, cv::MARKER_CROSS);
  if (content.skipped_nodes)
    drawNodes(canvas, *content.skipped_nodes, kSkipped, cv::MARKER_TILTED_CROSS);
  if (content.path) {
    drawPixelPath(canvas, content.path->pixels(false), kTruePath);
    drawPixelPath(canvas, content.path->pixels(true), kEstimatePath);
  } else {
    drawPath(canvas, *content.trajectory, false, kTruePath);
    drawPath(canvas, *content.trajectory, true, kEstimatePath);
  }
  drawMarbles(canvas, *content.marbles, content.marble_radius_m);
  if (content.false_marbles)
    drawFalseMarbles(canvas, *content.false_marbles, content.marble_radius_m);
  if (content.people) drawPeople(canvas, *content.people, content.person_radius_m);
  drawCollisions(canvas, *content.collisions);
  if (content.path && content.path->first()) {
    drawRobot(canvas, content.path->first()->truth, content.robot_radius_m, kText);
    drawRobot(canvas, content.path->last()->truth, content.robot_radius_m, kTruePath);
  } else if (!content.path && !content.trajectory->empty()) {
    drawRobot(canvas, content.trajectory->front().truth, content.robot_radius_m, kText);
    drawRobot(canvas, content.trajectory->back().truth, content.robot_radius_m, kTruePath);
  }
  drawLegend(canvas.image(), content.title, content.people && !content.people->empty());
  if (!cv::imwrite(png_path, canvas.image())) throw RunError(png_path + ": cannot write PNG");
}

}  // namespace marblebot
