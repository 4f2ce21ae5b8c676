// rooms.png (report/rooms_image.h), drawn on the report's map canvas.
#include "marblebot/report/rooms_image.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "canvas.h"
#include "drawing.h"

namespace marblebot {
namespace {

using report_detail::Canvas;
using report_detail::drawText;

constexpr int kTitlePx = 28;     // white band above the map
constexpr double kMaxScale = 2;  // px per cell at most
const cv::Scalar kOutline(120, 90, 60);
const cv::Scalar kDiagonal(0, 200, 230);  // yellow, as the seed's figure 5
const cv::Scalar kNode(200, 80, 20);      // blue
const cv::Scalar kViewpoint(180, 40, 160);
const cv::Scalar kRoute(20, 20, 220);  // red
const cv::Scalar kStart(40, 160, 40);
const cv::Scalar kText(20, 20, 20);
const cv::Vec3b kUncovered(60, 60, 255);

/// A pastel colour per cell id, deterministic (golden-ratio hue steps).
cv::Vec3b cellTint(int id) {
  const double hue = std::fmod(id * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 60, 245)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

// The map at grid resolution: free cells tinted by their room, uncovered cells red.
cv::Mat roomCells(const OccupancyGrid& grid, const RoomDecomposition& rooms) {
  cv::Mat cells = Canvas::greyCells(grid);
  for (int r = 0; r < grid.rows(); ++r)
    for (int c = 0; c < grid.cols(); ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * grid.cols() + c;
      if (grid.at({c, r}) == CellState::kFree && !rooms.cell_label.empty() &&
          rooms.cell_label[i] >= 0)
        cells.at<cv::Vec3b>(r, c) = cellTint(rooms.cell_label[i]);
      if (!rooms.coverage_mask.empty() && rooms.coverage_mask[i] == 2)
        cells.at<cv::Vec3b>(r, c) = kUncovered;
    }
  return cells;
}

void drawCellOutlines(Canvas& canvas, const RoomDecomposition& rooms, int thin) {
  for (const RoomCell& cell : rooms.cells) {
    std::vector<cv::Point> outline;
    for (const Point2& p : cell.polygon) outline.push_back(canvas.toPixel(p));
    cv::polylines(canvas.image(), outline, true, kOutline, 1, cv::LINE_AA);
    cv::line(canvas.image(), canvas.toPixel(cell.diagonal_from), canvas.toPixel(cell.diagonal_to),
             kDiagonal, thin, cv::LINE_AA);
  }
}

// The route along the legs (or straight between consecutive stops).
void drawRoute(Canvas& canvas, const RoomDecomposition& rooms, const Route& route, Point2 start,
               const std::vector<std::vector<Point2>>& legs, int thin) {
  std::vector<Point2> stops{start};
  for (int id : route.order) stops.push_back(rooms.nodes[id].position);
  for (std::size_t k = 1; k < stops.size(); ++k) {
    std::vector<cv::Point> line;
    if (k - 1 < legs.size() && legs[k - 1].size() >= 2)
      for (const Point2& p : legs[k - 1]) line.push_back(canvas.toPixel(p));
    else
      line = {canvas.toPixel(stops[k - 1]), canvas.toPixel(stops[k])};
    cv::polylines(canvas.image(), line, false, kRoute, thin + 1, cv::LINE_AA);
  }
}

// Nodes, numbered in visiting order (unvisited ones with their id in brackets).
void drawNodes(Canvas& canvas, const RoomDecomposition& rooms, const Route& route, int radius,
               double font) {
  std::vector<int> visit(rooms.nodes.size(), -1);
  for (std::size_t k = 0; k < route.order.size(); ++k)
    visit[route.order[k]] = static_cast<int>(k) + 1;
  for (const RoomNode& node : rooms.nodes) {
    const cv::Point p = canvas.toPixel(node.position);
    const cv::Scalar colour = node.kind == NodeKind::kViewpoint ? kViewpoint : kNode;
    cv::circle(canvas.image(), p, radius, colour, cv::FILLED, cv::LINE_AA);
    std::string label = std::to_string(visit[node.id] > 0 ? visit[node.id] : node.id);
    if (visit[node.id] <= 0) label.insert(0, 1, '('), label.push_back(')');  // not on the route
    drawText(canvas.image(), label, p + cv::Point(radius, -radius), font, report_detail::kWhite, 3);
    drawText(canvas.image(), label, p + cv::Point(radius, -radius), font, kText, 1);
  }
}

}  // namespace

void writeRoomsPng(const OccupancyGrid& grid, const RoomDecomposition& rooms, const Route& route,
                   Point2 start, const std::vector<std::vector<Point2>>& legs,
                   const std::string& title, int max_px, const std::string& path) {
  Canvas canvas(grid, max_px, kMaxScale, kTitlePx);
  canvas.drawMap(roomCells(grid, rooms), cv::INTER_NEAREST);
  const int thin = std::max(1, static_cast<int>(std::lround(canvas.scale() * 0.6)));
  drawCellOutlines(canvas, rooms, thin);
  drawRoute(canvas, rooms, route, start, legs, thin);
  const int radius = std::max(5, static_cast<int>(std::lround(canvas.scale() * 6)));
  const double font = std::max(0.4, canvas.scale() * 0.45);
  drawNodes(canvas, rooms, route, radius, font);
  const cv::Point s = canvas.toPixel(start);
  cv::drawMarker(canvas.image(), s, kStart, cv::MARKER_STAR, 4 * radius, 2, cv::LINE_AA);
  drawText(canvas.image(), "0", s + cv::Point(radius, radius * 2), font, kStart, 2);
  drawText(canvas.image(), title, {6, kTitlePx - 8}, 0.55, kText, 1);
  report_detail::writePng(canvas.image(), path, report_detail::PngCompression::kOpenCvDefault);
}

}  // namespace marblebot
