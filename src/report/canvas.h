#pragma once
// A map image to draw on: world metres -> pixels, the occupancy grid as background (private to
// the report library: overview.png, the video's map view and rooms.png).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::report_detail {

// World metres -> pixels: the grid scaled by min(max_scale, max_px / its longer side) px per
// cell, below a white band of top_px rows (for a title; 0 for none).
class Canvas {
 public:
  /// The map in grey (greyCells), area-averaged to the canvas scale.
  Canvas(const OccupancyGrid& grid, int max_px, double max_scale = 4.0)
      : Canvas(grid, max_px, max_scale, 0) {
    drawMap(greyCells(grid), cv::INTER_AREA);
  }
  /// A white canvas; the caller draws the map with drawMap.
  Canvas(const OccupancyGrid& grid, int max_px, double max_scale, int top_px)
      : grid_(grid), top_px_(top_px) {
    scale_ = scaleFor(grid, max_px, max_scale);
    image_ = cv::Mat(static_cast<int>(grid.rows() * scale_) + top_px,
                     static_cast<int>(grid.cols() * scale_), CV_8UC3, cv::Scalar(255, 255, 255));
  }
  /// One BGR pixel per cell, row 0 on top: free 250, occupied 40, unknown 170 grey.
  static cv::Mat greyCells(const OccupancyGrid& grid) {
    cv::Mat cells(grid.rows(), grid.cols(), CV_8UC3);
    for (int r = 0; r < grid.rows(); ++r)
      for (int c = 0; c < grid.cols(); ++c) {
        const CellState s = grid.at({c, r});
        const uchar v = s == CellState::kFree ? 250 : s == CellState::kOccupied ? 40 : 170;
        cells.at<cv::Vec3b>(r, c) = {v, v, v};
      }
    return cells;
  }
  /// Scales `cells` (one pixel per grid cell) into the map area with cv::resize's
  /// `interpolation` (cv::INTER_AREA, cv::INTER_NEAREST, ...).
  void drawMap(const cv::Mat& cells, int interpolation) {
    cv::Mat area = image_(cv::Rect(0, top_px_, image_.cols, image_.rows - top_px_));
    cv::resize(cells, area, area.size(), 0, 0, interpolation);
  }
  /// Pixels per grid cell of a canvas of the grid with its longer side at most max_px.
  static double scaleFor(const OccupancyGrid& grid, int max_px, double max_scale = 4.0) {
    const int longest = std::max(grid.cols(), grid.rows());
    return std::min(max_scale, static_cast<double>(max_px) / longest);
  }
  /// toPixel of a canvas with that scale and top band, without one (e.g. to keep a path).
  static cv::Point pixelOf(const OccupancyGrid& grid, double scale, int top_px, Point2 p) {
    double col, row;
    grid.worldToContinuous(p, col, row);
    return {static_cast<int>(std::lround(col * scale)),
            static_cast<int>(std::lround(row * scale)) + top_px};
  }
  cv::Point toPixel(Point2 p) const { return pixelOf(grid_, scale_, top_px_, p); }
  int metresToPixels(double m) const {
    return std::max(1, static_cast<int>(std::lround(m / grid_.resolution() * scale_)));
  }
  double scale() const { return scale_; }  ///< px per cell
  cv::Mat& image() { return image_; }

 private:
  const OccupancyGrid& grid_;
  double scale_ = 1.0;
  int top_px_ = 0;
  cv::Mat image_;
};

}  // namespace marblebot::report_detail
