#pragma once
// A map image to draw on: world metres -> pixels, the occupancy grid as background (private to
// the report library: overview.png and the video's map view).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "marblebot/core/pose.h"
#include "marblebot/map/occupancy_grid.h"

namespace marblebot::report_detail {

// World metres -> overview pixels.
class Canvas {
 public:
  Canvas(const OccupancyGrid& grid, int max_px, double max_scale = 4.0) : grid_(grid) {
    const int longest = std::max(grid.cols(), grid.rows());
    scale_ = std::min(max_scale, static_cast<double>(max_px) / longest);  // px per cell
    image_ = cv::Mat(static_cast<int>(grid.rows() * scale_), static_cast<int>(grid.cols() * scale_),
                     CV_8UC3);
    drawMap();
  }
  cv::Point toPixel(Point2 p) const {
    double col, row;
    grid_.worldToContinuous(p, col, row);
    return {static_cast<int>(std::lround(col * scale_)),
            static_cast<int>(std::lround(row * scale_))};
  }
  int metresToPixels(double m) const {
    return std::max(1, static_cast<int>(std::lround(m / grid_.resolution() * scale_)));
  }
  cv::Mat& image() { return image_; }

 private:
  void drawMap() {
    cv::Mat cells(grid_.rows(), grid_.cols(), CV_8UC3);
    for (int r = 0; r < grid_.rows(); ++r)
      for (int c = 0; c < grid_.cols(); ++c) {
        const CellState s = grid_.at({c, r});
        const uchar v = s == CellState::kFree ? 250 : s == CellState::kOccupied ? 40 : 170;
        cells.at<cv::Vec3b>(r, c) = {v, v, v};
      }
    cv::resize(cells, image_, image_.size(), 0, 0, cv::INTER_AREA);
  }
  const OccupancyGrid& grid_;
  double scale_ = 1.0;
  cv::Mat image_;
};

}  // namespace marblebot::report_detail
