// rooms.png and the strategy plot, drawn with OpenCV.
#include "marblebot/rooms/rooms_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

const cv::Scalar kOutline(120, 90, 60);
const cv::Scalar kDiagonal(0, 200, 230);  // yellow, as the seed's figure 5
const cv::Scalar kNode(200, 80, 20);      // blue
const cv::Scalar kViewpoint(180, 40, 160);
const cv::Scalar kRoute(20, 20, 220);  // red
const cv::Scalar kStart(40, 160, 40);
const cv::Scalar kText(20, 20, 20);

/// A pastel colour per cell id, deterministic (golden-ratio hue steps).
cv::Vec3b cellTint(int id) {
  const double hue = std::fmod(id * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 60, 245)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

class Canvas {
 public:
  Canvas(const OccupancyGrid& grid, int max_px, int title_px) : grid_(grid), title_px_(title_px) {
    scale_ = std::min(2.0, static_cast<double>(max_px) / std::max(grid.cols(), grid.rows()));
  }
  cv::Point toPixel(Point2 p) const {
    double col, row;
    grid_.worldToContinuous(p, col, row);
    return {static_cast<int>(std::lround(col * scale_)),
            static_cast<int>(std::lround(row * scale_)) + title_px_};
  }
  double scale() const { return scale_; }
  int width() const { return static_cast<int>(grid_.cols() * scale_); }
  int height() const { return static_cast<int>(grid_.rows() * scale_) + title_px_; }

 private:
  const OccupancyGrid& grid_;
  double scale_;
  int title_px_;
};

void writePng(const cv::Mat& image, const std::string& path) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw InputError(path + ": cannot write the image");
}

}  // namespace

void writeRoomsPng(const OccupancyGrid& grid, const RoomDecomposition& rooms, const Route& route,
                   Point2 start, const std::vector<std::vector<Point2>>& legs,
                   const std::string& title, int max_px, const std::string& path) {
  const int title_px = 28;
  const Canvas canvas(grid, max_px, title_px);
  // Map with tinted cells and uncovered cells, at grid resolution, then scaled.
  cv::Mat cells(grid.rows(), grid.cols(), CV_8UC3);
  for (int r = 0; r < grid.rows(); ++r)
    for (int c = 0; c < grid.cols(); ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * grid.cols() + c;
      const CellState s = grid.at({c, r});
      cv::Vec3b v = s == CellState::kFree       ? cv::Vec3b(250, 250, 250)
                    : s == CellState::kOccupied ? cv::Vec3b(40, 40, 40)
                                                : cv::Vec3b(170, 170, 170);
      if (s == CellState::kFree && !rooms.cell_label.empty() && rooms.cell_label[i] >= 0)
        v = cellTint(rooms.cell_label[i]);
      if (!rooms.coverage_mask.empty() && rooms.coverage_mask[i] == 2) v = cv::Vec3b(60, 60, 255);
      cells.at<cv::Vec3b>(r, c) = v;
    }
  cv::Mat image(canvas.height(), canvas.width(), CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat body = image(cv::Rect(0, title_px, canvas.width(), canvas.height() - title_px));
  cv::resize(cells, body, body.size(), 0, 0, cv::INTER_NEAREST);

  const int thin = std::max(1, static_cast<int>(std::lround(canvas.scale() * 0.6)));
  for (const RoomCell& cell : rooms.cells) {
    std::vector<cv::Point> outline;
    for (const Point2& p : cell.polygon) outline.push_back(canvas.toPixel(p));
    cv::polylines(image, outline, true, kOutline, 1, cv::LINE_AA);
    cv::line(image, canvas.toPixel(cell.diagonal_from), canvas.toPixel(cell.diagonal_to), kDiagonal,
             thin, cv::LINE_AA);
  }
  // Route along the legs (or straight between consecutive points).
  std::vector<Point2> stops{start};
  for (int id : route.order) stops.push_back(rooms.nodes[id].position);
  for (std::size_t k = 1; k < stops.size(); ++k) {
    std::vector<cv::Point> line;
    if (k - 1 < legs.size() && legs[k - 1].size() >= 2)
      for (const Point2& p : legs[k - 1]) line.push_back(canvas.toPixel(p));
    else
      line = {canvas.toPixel(stops[k - 1]), canvas.toPixel(stops[k])};
    cv::polylines(image, line, false, kRoute, thin + 1, cv::LINE_AA);
  }
  // Nodes, numbered in visiting order (unvisited ones with their id in brackets).
  std::vector<int> visit(rooms.nodes.size(), -1);
  for (std::size_t k = 0; k < route.order.size(); ++k)
    visit[route.order[k]] = static_cast<int>(k) + 1;
  const int radius = std::max(5, static_cast<int>(std::lround(canvas.scale() * 6)));
  const double font = std::max(0.4, canvas.scale() * 0.45);
  for (const RoomNode& node : rooms.nodes) {
    const cv::Point p = canvas.toPixel(node.position);
    const cv::Scalar colour = node.kind == NodeKind::kViewpoint ? kViewpoint : kNode;
    cv::circle(image, p, radius, colour, cv::FILLED, cv::LINE_AA);
    std::string label = std::to_string(visit[node.id] > 0 ? visit[node.id] : node.id);
    if (visit[node.id] <= 0) label.insert(0, 1, '('), label.push_back(')');  // not on the route
    cv::putText(image, label, p + cv::Point(radius, -radius), cv::FONT_HERSHEY_SIMPLEX, font,
                cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
    cv::putText(image, label, p + cv::Point(radius, -radius), cv::FONT_HERSHEY_SIMPLEX, font, kText,
                1, cv::LINE_AA);
  }
  const cv::Point s = canvas.toPixel(start);
  cv::drawMarker(image, s, kStart, cv::MARKER_STAR, 4 * radius, 2, cv::LINE_AA);
  cv::putText(image, "0", s + cv::Point(radius, radius * 2), cv::FONT_HERSHEY_SIMPLEX, font, kStart,
              2, cv::LINE_AA);
  cv::putText(image, title, {6, title_px - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.55, kText, 1,
              cv::LINE_AA);
  writePng(image, path);
}

void writeRatioPlot(const std::vector<RatioPlotSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, double reference_y,
                    const std::string& path) {
  const int width = 900, height = 500, left = 70, right = 20, top = 40, bottom = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::size_t count = 1;
  double y_min = reference_y, y_max = reference_y;
  for (const RatioPlotSeries& s : series) {
    count = std::max(count, s.y.size());
    for (double y : s.y)
      if (std::isfinite(y)) y_min = std::min(y_min, y), y_max = std::max(y_max, y);
  }
  y_min = std::min(y_min, 1.0);
  if (y_max - y_min < 1e-6) y_max = y_min + 0.1;
  const double pad = 0.05 * (y_max - y_min);
  y_min -= pad, y_max += pad;
  auto px = [&](double i, double y) {
    const double fx = count > 1 ? i / (count - 1) : 0.5;
    return cv::Point(
        left + static_cast<int>(fx * (width - left - right)),
        top + static_cast<int>((y_max - y) / (y_max - y_min) * (height - top - bottom)));
  };
  cv::rectangle(image, {left, top}, {width - right, height - bottom}, cv::Scalar(0, 0, 0), 1);
  for (int t = 0; t <= 4; ++t) {
    const double y = y_min + (y_max - y_min) * t / 4;
    const cv::Point p = px(0, y);
    cv::line(image, {left - 4, p.y}, {left, p.y}, cv::Scalar(0, 0, 0));
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", y);
    cv::putText(image, text, {4, p.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kText, 1, cv::LINE_AA);
  }
  const cv::Point r0 = px(0, reference_y), r1 = px(static_cast<double>(count - 1), reference_y);
  cv::line(image, {left, r0.y}, {width - right, r1.y}, cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  const cv::Scalar colours[] = {cv::Scalar(200, 90, 20), cv::Scalar(0, 140, 255),
                                cv::Scalar(60, 170, 40), cv::Scalar(200, 40, 200)};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const cv::Scalar colour = colours[k % 4];
    for (std::size_t i = 0; i < series[k].y.size(); ++i) {
      if (!std::isfinite(series[k].y[i])) continue;
      const cv::Point p = px(static_cast<double>(i), series[k].y[i]);
      cv::circle(image, p, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::putText(image, series[k].name, {left + 10 + 120 * static_cast<int>(k), top - 8},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 2, cv::LINE_AA);
  }
  cv::putText(image, title, {left + 260, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kText, 1,
              cv::LINE_AA);
  cv::putText(image, x_label, {width / 2 - 60, height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kText,
              1, cv::LINE_AA);
  cv::putText(image, y_label, {4, top - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kText, 1, cv::LINE_AA);
  writePng(image, path);
}

}  // namespace marblebot
