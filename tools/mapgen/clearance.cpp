#include "clearance.h"

#include <opencv2/imgproc.hpp>

#include "grid_map.h"

namespace marblebot::mapgen {

double centreDistancePx(double surface_clearance_m, double resolution_m) {
  return surface_clearance_m / resolution_m + 0.5;
}

cv::Mat clearancePx(const cv::Mat& image) {
  const cv::Mat free_mask = (image == kFreePixel);
  cv::Mat distance;
  cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance;
}

cv::Mat robotFits(const cv::Mat& clearance_px, double resolution_m) {
  return clearance_px >= centreDistancePx(kRobotClearance_m, resolution_m);
}

cv::Mat componentOf(const cv::Mat& mask, cv::Point seed, int connectivity) {
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n =
      cv::connectedComponentsWithStats(mask, labels, stats, centroids, connectivity, CV_32S);
  int label = 0;
  const cv::Rect bounds(0, 0, mask.cols, mask.rows);
  if (bounds.contains(seed)) label = labels.at<int>(seed);
  if (label == 0) {
    int best_area = 0;
    for (int l = 1; l < n; ++l) {
      if (stats.at<int>(l, cv::CC_STAT_AREA) > best_area) {
        best_area = stats.at<int>(l, cv::CC_STAT_AREA);
        label = l;
      }
    }
  }
  if (label == 0) return cv::Mat::zeros(mask.size(), CV_8UC1);
  return labels == label;
}

cv::Mat grow(const cv::Mat& mask, double radius_px) {
  const cv::Mat outside = (mask == 0);
  cv::Mat distance;
  cv::distanceTransform(outside, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance <= radius_px;
}

}  // namespace marblebot::mapgen
