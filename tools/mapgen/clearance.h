// Clearance and reachability on an 8-bit map (free = kFreePixel, anything else blocks), in
// pixels. Distances are from a pixel's centre to the nearest blocking pixel's centre, so the
// clearance to that pixel's surface is half a pixel less; the thresholds below allow for it.
#pragma once

#include <opencv2/core.hpp>

namespace marblebot::mapgen {

// Robot radius 0.25 m + margin 0.05 m: the clearance (to wall surfaces) every reachable place
// keeps, in metres. The start pose keeps kStartClearance_m.
constexpr double kRobotClearance_m = 0.30;
constexpr double kStartClearance_m = 0.60;

// Centre-to-centre distance (px) that guarantees `surface_clearance_m` to wall surfaces.
double centreDistancePx(double surface_clearance_m, double resolution_m);

// CV_32F: distance (px) of every free pixel to the nearest non-free pixel, 0 elsewhere.
cv::Mat clearancePx(const cv::Mat& image);

// CV_8U 0/255: pixels where the robot (kRobotClearance_m) fits.
cv::Mat robotFits(const cv::Mat& clearance_px, double resolution_m);

// CV_8U 0/255: the component of `mask` (4- or 8-connected) that holds `seed` (or, when the
// seed is not in the mask, the largest component). Empty mask -> all zero.
cv::Mat componentOf(const cv::Mat& mask, cv::Point seed, int connectivity = 4);

// CV_8U 0/255: pixels within `radius_px` of a nonzero pixel of `mask` (the mask included).
cv::Mat grow(const cv::Mat& mask, double radius_px);

}  // namespace marblebot::mapgen
