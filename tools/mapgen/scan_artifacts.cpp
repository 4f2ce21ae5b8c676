#include "scan_artifacts.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "clearance.h"
#include "grid_map.h"

namespace marblebot::mapgen {
namespace {

using Byte = unsigned char;

constexpr double kBumpLane_m = 0.8;    // a bump only where the plan's passage is >= 0.8 m wide
constexpr double kSliver_m2 = 0.1;     // robot-fit regions smaller than this are slivers
constexpr double kSpeckLane_m = 0.85;  // free beside a speck: 0.85 m less the speck, >= 0.7 m

// CV_32F: distance (px) of every pixel of `mask` == 0 to the nearest nonzero pixel.
cv::Mat distanceTo(const cv::Mat& mask) {
  cv::Mat distance;
  cv::distanceTransform(mask == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance;
}

// Wall pixels with a free 4-neighbour.
cv::Mat wallFaces(const cv::Mat& classes) {
  cv::Mat near_free;
  cv::dilate(classes == kFreePixel, near_free,
             cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  return near_free & (classes == kWallPixel);
}

int metresToPx(double metres, double res) {
  return static_cast<int>(std::lround(metres / res));
}

// Walks from `p` in direction `step` through wall pixels; the distance to the first free
// pixel within `limit` steps, or 0 when it meets anything else first.
int stepsToFree(const cv::Mat& classes, cv::Point p, cv::Point step, int limit) {
  const cv::Rect bounds(0, 0, classes.cols, classes.rows);
  for (int k = 1; k <= limit; ++k) {
    const cv::Point q = p + step * k;
    if (!bounds.contains(q)) return 0;
    const Byte v = classes.at<Byte>(q);
    if (v == kFreePixel) return k;
    if (v != kWallPixel) return 0;
  }
  return 0;
}

// The pixels of a gap through the wall at `p` across direction `across` (a run of wall with
// free at both ends, <= 7 px), `length` px long along the wall; empty if any row fails.
std::vector<cv::Point> gapPixels(const cv::Mat& classes, cv::Point p, cv::Point across,
                                 int length) {
  constexpr int kMaxThicknessPx = 7;
  const cv::Point along(across.y, across.x);
  std::vector<cv::Point> pixels;
  for (int k = 0; k < length; ++k) {
    const cv::Point q = p + along * k;
    if (!cv::Rect(0, 0, classes.cols, classes.rows).contains(q)) return {};
    if (classes.at<Byte>(q) != kWallPixel) return {};
    const int fwd = stepsToFree(classes, q, across, kMaxThicknessPx);
    const int back = stepsToFree(classes, q, -across, kMaxThicknessPx);
    if (fwd == 0 || back == 0 || fwd + back - 1 > kMaxThicknessPx) return {};
    for (int j = -back + 1; j < fwd; ++j) pixels.push_back(q + across * j);
  }
  return pixels;
}

bool farFromAll(const std::vector<cv::Point>& centres, cv::Point p, int min_px) {
  for (const cv::Point& c : centres) {
    const cv::Point d = c - p;
    if (d.x * d.x + d.y * d.y < min_px * min_px) return false;
  }
  return true;
}

// A speck shape of 1-3 pixels around the origin.
std::vector<cv::Point> speckShape(Rng& rng) {
  switch (rng.uniformInt(0, 4)) {
    case 0:
      return {{0, 0}};
    case 1:
      return {{0, 0}, {1, 0}};
    case 2:
      return {{0, 0}, {0, 1}};
    case 3:
      return {{0, 0}, {1, 0}, {0, 1}};
    default:
      return {{0, 0}, {1, 1}, {1, 0}};
  }
}

// Whether every non-free pixel within `radius_px` of p lies strictly on the side of its
// nearest one (seen from p): then an obstacle at p leaves a free lane of `radius_px` on the
// other side, and closes nothing. True when there is none.
bool obstaclesOnOneSide(const cv::Mat& classes, cv::Point p, int radius_px) {
  std::vector<cv::Point> near;
  cv::Point nearest;
  int nearest_d2 = radius_px * radius_px + 1;
  for (int dy = -radius_px; dy <= radius_px; ++dy) {
    for (int dx = -radius_px; dx <= radius_px; ++dx) {
      const int d2 = dx * dx + dy * dy;
      const cv::Point q(p.x + dx, p.y + dy);
      if (d2 > radius_px * radius_px || d2 == 0) continue;
      const bool inside = q.x >= 0 && q.y >= 0 && q.x < classes.cols && q.y < classes.rows;
      if (inside && classes.at<Byte>(q) == kFreePixel) continue;
      near.emplace_back(dx, dy);
      if (d2 < nearest_d2) {
        nearest_d2 = d2;
        nearest = {dx, dy};
      }
    }
  }
  for (const cv::Point& q : near) {
    if (q.dot(nearest) <= 0) return false;
  }
  return true;
}

struct SpeckRules {
  int spacing_px = 0;  // between speck centres (the start counts as one)
  int lane_px = 0;     // free lane kept beside every speck
  std::vector<cv::Point> centres;
};

// Places up to `wanted` specks at pixels drawn from `candidates`.
void placeSpecks(cv::Mat& classes, cv::Mat& added, const std::vector<cv::Point>& candidates,
                 int wanted, SpeckRules& rules, Rng& rng) {
  if (candidates.empty()) return;
  const cv::Rect bounds(0, 0, classes.cols, classes.rows);
  int placed = 0;
  for (int attempt = 0; attempt < 4 * wanted && placed < wanted; ++attempt) {
    const cv::Point p = candidates[rng.uniformInt(0, static_cast<int>(candidates.size()) - 1)];
    const std::vector<cv::Point> shape = speckShape(rng);
    if (!farFromAll(rules.centres, p, rules.spacing_px)) continue;
    bool usable = true;
    for (const cv::Point& d : shape) {
      usable = usable && bounds.contains(p + d) && classes.at<Byte>(p + d) == kFreePixel &&
               obstaclesOnOneSide(classes, p + d, rules.lane_px);
    }
    if (!usable) continue;
    for (const cv::Point& d : shape) {
      classes.at<Byte>(p + d) = kWallPixel;
      added.at<Byte>(p + d) = 255;
    }
    rules.centres.push_back(p);
    ++placed;
  }
}

// The components of `mask` (4-connected) of at least `min_px` pixels.
cv::Mat withoutSlivers(const cv::Mat& mask, int min_px) {
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4, CV_32S);
  cv::Mat kept = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (int label = 1; label < n; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) >= min_px) kept.setTo(255, labels == label);
  }
  return kept;
}

// Whether a bump at free pixel p (within 2 px of an obstacle) leaves the passage across it at
// least `lane_px` wide in the plan: the point `lane_px` / 2 from p, away from the obstacle,
// has `lane_px` / 2 of plan clearance.
bool wideAcross(const cv::Mat& classes, const cv::Mat& plan_clearance_px, cv::Point p,
                double lane_px) {
  static const cv::Point kSteps[] = {{1, 0},  {-1, 0},  {0, 1}, {0, -1}, {1, 1}, {1, -1},
                                     {-1, 1}, {-1, -1}, {2, 0}, {-2, 0}, {0, 2}, {0, -2}};
  const cv::Rect bounds(0, 0, classes.cols, classes.rows);
  for (const cv::Point& step : kSteps) {
    const cv::Point q = p + step;
    if (bounds.contains(q) && classes.at<Byte>(q) == kFreePixel) continue;
    const double norm = std::hypot(step.x, step.y);
    const double half = lane_px / 2.0;
    const cv::Point m(static_cast<int>(std::lround(p.x - step.x / norm * half)),
                      static_cast<int>(std::lround(p.y - step.y / norm * half)));
    return bounds.contains(m) && plan_clearance_px.at<float>(m) >= half;
  }
  return false;
}

}  // namespace

cv::Mat smoothNoise(cv::Size size, int cell_px, Rng& rng) {
  const int gw = size.width / cell_px + 2;
  const int gh = size.height / cell_px + 2;
  std::vector<double> grid(static_cast<std::size_t>(gw) * gh);
  for (double& v : grid) v = rng.uniform01();
  cv::Mat noise(size, CV_32F);
  for (int row = 0; row < size.height; ++row) {
    const int iy = row / cell_px;
    const double fy = static_cast<double>(row % cell_px) / cell_px;
    for (int col = 0; col < size.width; ++col) {
      const int ix = col / cell_px;
      const double fx = static_cast<double>(col % cell_px) / cell_px;
      const double* g0 = &grid[static_cast<std::size_t>(iy) * gw + ix];
      const double* g1 = g0 + gw;
      const double top = g0[0] + (g0[1] - g0[0]) * fx;
      const double bottom = g1[0] + (g1[1] - g1[0]) * fx;
      noise.at<float>(row, col) = static_cast<float>(top + (bottom - top) * fy);
    }
  }
  return noise;
}

void hideUnseenPockets(cv::Mat& classes, cv::Point start) {
  const cv::Mat free_mask = (classes == kFreePixel);
  const cv::Mat seen = componentOf(free_mask, start, 8);
  classes.setTo(kUnknownPixel, free_mask & (seen == 0));
}

void recessThickFaces(cv::Mat& classes, Rng& rng) {
  const cv::Mat depth = distanceTo(classes != kWallPixel);
  cv::Mat thick;
  cv::dilate(depth >= 3.0, thick, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  const cv::Mat candidates = wallFaces(classes) & thick;
  const cv::Mat noise = smoothNoise(classes.size(), 6, rng);
  for (int row = 0; row < classes.rows; ++row) {
    for (int col = 0; col < classes.cols; ++col) {
      if (!candidates.at<Byte>(row, col)) continue;
      const bool recess = noise.at<float>(row, col) < 0.18f || rng.chance(0.06);
      if (recess) classes.at<Byte>(row, col) = kFreePixel;
    }
  }
}

int addRaggedBumps(cv::Mat& classes, const cv::Mat& plan_clearance_px, cv::Mat& added, double res,
                   Rng& rng) {
  const double lane_px = kBumpLane_m / res;
  const cv::Mat clearance = clearancePx(classes);
  const cv::Mat noise = smoothNoise(classes.size(), 5, rng);
  int bumps = 0;
  for (int row = 0; row < classes.rows; ++row) {
    for (int col = 0; col < classes.cols; ++col) {
      const float d = clearance.at<float>(row, col);
      if (d <= 0.0f || d > 2.0f) continue;
      const float n = noise.at<float>(row, col);
      float depth = n > 0.82f ? 2.0f : (n > 0.55f ? 1.0f : 0.0f);
      if (depth == 0.0f && d <= 1.0f && rng.chance(0.12)) depth = 1.0f;
      if (d > depth || !wideAcross(classes, plan_clearance_px, {col, row}, lane_px)) continue;
      classes.at<Byte>(row, col) = kWallPixel;
      added.at<Byte>(row, col) = 255;
      ++bumps;
    }
  }
  return bumps;
}

int cutThinWallGaps(cv::Mat& classes, double res, Rng& rng) {
  std::vector<cv::Point> faces;
  cv::findNonZero(wallFaces(classes), faces);
  if (faces.empty()) return 0;
  const int wanted = static_cast<int>(faces.size() * 0.003) + 1;
  const int spacing_px = metresToPx(1.0, res);
  std::vector<cv::Point> centres;
  for (int attempt = 0; attempt < 6 * wanted && static_cast<int>(centres.size()) < wanted;
       ++attempt) {
    const cv::Point p = faces[rng.uniformInt(0, static_cast<int>(faces.size()) - 1)];
    const int length = rng.uniformInt(1, 3);
    const cv::Point across = rng.chance(0.5) ? cv::Point(1, 0) : cv::Point(0, 1);
    if (!farFromAll(centres, p, spacing_px)) continue;
    const std::vector<cv::Point> gap = gapPixels(classes, p, across, length);
    if (gap.empty()) continue;
    for (const cv::Point& q : gap) classes.at<Byte>(q) = kFreePixel;
    centres.push_back(p);
  }
  return static_cast<int>(centres.size());
}

void hideWallInteriors(cv::Mat& classes, Rng& rng) {
  const cv::Mat to_free = distanceTo(classes == kFreePixel);
  const cv::Mat noise = smoothNoise(classes.size(), 8, rng);
  for (int row = 0; row < classes.rows; ++row) {
    for (int col = 0; col < classes.cols; ++col) {
      if (classes.at<Byte>(row, col) != kWallPixel) continue;
      const float seen_px = 1.0f + std::floor(noise.at<float>(row, col) * 3.0f);
      if (to_free.at<float>(row, col) > seen_px) classes.at<Byte>(row, col) = kUnknownPixel;
    }
  }
}

int addClutterSpecks(cv::Mat& classes, cv::Mat& added, cv::Point start, double res, Rng& rng) {
  const cv::Mat clearance = clearancePx(classes);
  const double near_lo = 0.15 / res;
  const double near_hi = 0.5 / res;
  std::vector<cv::Point> near_candidates;
  std::vector<cv::Point> open_candidates;
  cv::findNonZero((clearance >= near_lo) & (clearance <= near_hi), near_candidates);
  cv::findNonZero(clearance > near_hi, open_candidates);
  const double free_m2 = cv::countNonZero(classes == kFreePixel) * res * res;
  const int faces = cv::countNonZero(wallFaces(classes));
  SpeckRules rules{metresToPx(1.0, res), metresToPx(kSpeckLane_m, res), {start}};
  placeSpecks(classes, added, near_candidates, static_cast<int>(faces * 0.004), rules, rng);
  placeSpecks(classes, added, open_candidates, static_cast<int>(free_m2 / 6.0), rules, rng);
  return static_cast<int>(rules.centres.size()) - 1;
}

int keepPassagesOpen(cv::Mat& classes, const cv::Mat& plan, cv::Mat& added, cv::Point start,
                     double res) {
  const cv::Mat plan_reached = componentOf(robotFits(clearancePx(plan), res), start);
  double radius_px = 0.6 / res;
  const int sliver_px = static_cast<int>(kSliver_m2 / (res * res));
  int removed = 0;
  for (int round = 0; round < 8; ++round) {
    const cv::Mat fits = robotFits(clearancePx(classes), res);
    const cv::Mat reached = componentOf(fits, start);
    const cv::Mat cut_off = withoutSlivers(plan_reached & fits & (reached == 0), sliver_px);
    if (cv::countNonZero(cut_off) == 0) return removed;
    const cv::Mat revert = grow(cut_off, radius_px) & added;
    removed += cv::countNonZero(revert);
    classes.setTo(kFreePixel, revert);
    added.setTo(0, revert);
    radius_px *= 2.0;
  }
  removed += cv::countNonZero(added);
  classes.setTo(kFreePixel, added);  // last resort: no added obstacle at all
  added.setTo(0);
  return removed;
}

cv::Mat shadeScan(const cv::Mat& classes, Rng& rng) {
  cv::Mat grey = classes.clone();
  const cv::Mat noise = smoothNoise(classes.size(), 8, rng);
  cv::Mat near_wall;
  cv::dilate(classes == kWallPixel, near_wall,
             cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  for (int row = 0; row < classes.rows; ++row) {
    for (int col = 0; col < classes.cols; ++col) {
      const Byte v = classes.at<Byte>(row, col);
      if (v == kWallPixel) {
        const bool grey_stretch = noise.at<float>(row, col) > 0.7f;
        if (grey_stretch || rng.chance(0.12)) {
          grey.at<Byte>(row, col) = static_cast<Byte>(rng.uniformInt(10, 80));
        }
      } else if (v == kUnknownPixel && near_wall.at<Byte>(row, col) && rng.chance(0.3)) {
        grey.at<Byte>(row, col) = static_cast<Byte>(rng.uniformInt(100, 200));
      }
    }
  }
  return grey;
}

}  // namespace marblebot::mapgen
