#pragma once
// Brown distortion in OpenCV's convention (cv::projectPoints, "Learning OpenCV" ch. 11; Brown,
// 1966), applied to focal-normalised coordinates (x, y) = (X / Z, Y / Z), and its inverse by
// Newton's method. Private to the simulator: the vision module has its own, independent code.
#include <cmath>

#include "marblebot/core/config.h"

namespace marblebot::camera_geometry {

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

inline Distortion distortionOf(const CameraConfig& c) {
  return {c.k1, c.k2, c.p1, c.p2, c.k3};
}

/// Undistorted normalised (x, y) -> distorted normalised (xd, yd).
inline void distort(const Distortion& d, double x, double y, double& xd, double& yd) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
}

/// Inverse of distort by Newton's method from (xd, yd); returns false when it does not converge
/// to 1e-12 (outside the distortion's monotone region).
inline bool undistort(const Distortion& d, double xd, double yd, double& x, double& y) {
  x = xd;
  y = yd;
  for (int iteration = 0; iteration < 50; ++iteration) {
    double fx = 0, fy = 0;
    distort(d, x, y, fx, fy);
    fx -= xd;
    fy -= yd;
    if (std::abs(fx) < 1e-13 && std::abs(fy) < 1e-13) return true;
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);  // d radial / d r2
    const double a = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    const double b = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    const double c = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    const double e = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
    const double det = a * e - b * c;
    if (!(std::abs(det) > 1e-12)) return false;
    x -= (e * fx - b * fy) / det;
    y -= (-c * fx + a * fy) / det;
  }
  double fx = 0, fy = 0;
  distort(d, x, y, fx, fy);
  return std::abs(fx - xd) < 1e-10 && std::abs(fy - yd) < 1e-10;
}

/// Largest undistorted radius up to which the radial part of the distortion is increasing
/// (beyond it the polynomial folds back and points would project into the image wrongly).
inline double monotoneRadius(const Distortion& d) {
  double r = 0.0;
  for (int i = 1; i <= 4000; ++i) {
    const double rr = i * 0.001;
    const double r2 = rr * rr;
    // d(r * radial)/dr = 1 + 3 k1 r^2 + 5 k2 r^4 + 7 k3 r^6
    if (1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + 7.0 * d.k3 * r2)) <= 0.0) break;
    r = rr;
  }
  return r;
}

}  // namespace marblebot::camera_geometry
