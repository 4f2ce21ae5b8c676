// renderScan: the steps of scan_artifacts.h in order, plus the margin, the start pose and a
// SLAM-like origin.
#include "scan.h"

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "clearance.h"
#include "scan_artifacts.h"

namespace marblebot::mapgen {
namespace {

constexpr std::uint64_t kScanStream = 2000;  // the seed's stream for scans (plans use 0..1000)

struct Margins {
  int left = 0;  // px of unknown added on each side
  int right = 0;
  int top = 0;
  int bottom = 0;
};

Margins drawMargins(double res, Rng& rng) {
  const int lo = static_cast<int>(std::lround(1.0 / res));
  const int hi = static_cast<int>(std::lround(3.0 / res));
  Margins m;
  m.left = rng.uniformInt(lo, hi);
  m.right = rng.uniformInt(lo, hi);
  m.top = rng.uniformInt(lo, hi);
  m.bottom = rng.uniformInt(lo, hi);
  return m;
}

// The plan's start pixel if it is free, else the free pixel with the largest clearance.
cv::Point startPixel(const GridMap& plan) {
  const cv::Rect bounds(0, 0, plan.image.cols, plan.image.rows);
  if (plan.start) {
    const cv::Point p = pixelAt(plan, {plan.start->x, plan.start->y});
    if (bounds.contains(p) && plan.image.at<unsigned char>(p) == kFreePixel) return p;
  }
  cv::Point best;
  cv::minMaxLoc(clearancePx(plan.image), nullptr, nullptr, nullptr, &best);
  return best;
}

// The scan's start: the plan's if it kept its clearance, else the reachable pixel with the
// largest clearance.
cv::Point keepStartClear(const cv::Mat& classes, cv::Point start, double res) {
  const cv::Mat clearance = clearancePx(classes);
  if (clearance.at<float>(start) >= centreDistancePx(kStartClearance_m, res)) return start;
  const cv::Mat reached = componentOf(robotFits(clearance, res), start);
  if (cv::countNonZero(reached) == 0) return start;
  cv::Point best = start;
  cv::minMaxLoc(clearance, nullptr, nullptr, nullptr, &best, reached);
  return best;
}

// SLAM maps put the world origin where mapping started: the start pose lands within a couple
// of metres of (0, 0), so the map's origin (its lower-left corner) is negative.
Point slamOrigin(const cv::Mat& image, cv::Point start, double res, Rng& rng) {
  const double dx_m = rng.steps(-2.0, 0.5, 0.05);
  const double dy_m = rng.steps(-2.0, 0.5, 0.05);
  const int start_row_from_bottom = image.rows - 1 - start.y;
  return {dx_m - start.x * res, dy_m - start_row_from_bottom * res};
}

// The plan's glass on the scan (issue #19): moved by the margins, kept where the scan is not
// free (a gap cut through a glass wall stays open), and grown onto the ragged bumps and
// specks added within 2 px of it (a glass wall's face is glass).
cv::Mat scanGlass(const cv::Mat& plan_glass, const Margins& m, const cv::Mat& classes,
                  const cv::Mat& added) {
  if (plan_glass.empty()) return {};
  cv::Mat glass;
  cv::copyMakeBorder(plan_glass, glass, m.top, m.bottom, m.left, m.right, cv::BORDER_CONSTANT,
                     cv::Scalar(0));
  cv::Mat near;
  cv::dilate(glass, near, cv::Mat::ones(5, 5, CV_8UC1));
  glass |= near & added;
  glass.setTo(0, classes == kFreePixel);
  return glass;
}

}  // namespace

GridMap renderScan(const GridMap& plan, std::uint64_t seed, ScanStats* stats) {
  Rng rng(seed, kScanStream);
  const double res = plan.resolution_m;
  cv::Mat base = plan.image.clone();
  cv::Point start = startPixel(plan);
  hideUnseenPockets(base, start);
  const Margins m = drawMargins(res, rng);
  cv::copyMakeBorder(base, base, m.top, m.bottom, m.left, m.right, cv::BORDER_CONSTANT,
                     cv::Scalar(kUnknownPixel));
  start += cv::Point(m.left, m.top);

  const cv::Mat base_clearance = clearancePx(base);
  cv::Mat classes = base.clone();
  cv::Mat added = cv::Mat::zeros(base.size(), CV_8UC1);
  ScanStats counts;
  recessThickFaces(classes, rng);
  counts.bump_px = addRaggedBumps(classes, base_clearance, added, res, rng);
  counts.gaps = cutThinWallGaps(classes, res, rng);
  hideWallInteriors(classes, rng);
  counts.specks = addClutterSpecks(classes, added, start, res, rng);
  counts.reverted_px = keepPassagesOpen(classes, base, added, start, res);
  start = keepStartClear(classes, start, res);
  if (stats) *stats = counts;

  GridMap scan;
  scan.glass = scanGlass(plan.glass, m, classes, added);
  scan.image = shadeScan(classes, rng);
  scan.resolution_m = res;
  scan.origin = slamOrigin(scan.image, start, res, rng);
  const double theta = plan.start ? plan.start->theta : 0.0;
  const Point centre = pixelCentre(scan, start.x, start.y);
  scan.start = Pose{centre.x, centre.y, theta};
  return scan;
}

}  // namespace marblebot::mapgen
