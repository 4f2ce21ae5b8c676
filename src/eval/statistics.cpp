#include "marblebot/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "marblebot/core/error.h"

namespace marblebot::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of I_x(a, b) (A&S 26.5.8) by the modified Lentz method; it converges
// fast for x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEpsilon = 1e-15;
  constexpr int kMaxTerms = 500;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    for (int even = 1; even >= 0; --even) {
      const double numerator =
          even ? m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m))
               : -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
      d = 1.0 + numerator * d;
      if (std::abs(d) < kTiny) d = kTiny;
      c = 1.0 + numerator / c;
      if (std::abs(c) < kTiny) c = kTiny;
      d = 1.0 / d;
      h *= d * c;
      if (!even && std::abs(d * c - 1.0) < kEpsilon) return h;
    }
  }
  return h;
}

double sampleMean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

std::vector<double> finiteValues(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  return finite;
}

}  // namespace

double regularizedIncompleteBeta(double a, double b, double x) {
  MB_ASSERT(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0, "incomplete beta out of its domain");
  if (x == 0.0 || x == 1.0) return x;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0))
    return std::exp(log_front) * betaContinuedFraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * betaContinuedFraction(b, a, 1.0 - x) / b;
}

double studentTCdf(double t, double dof) {
  MB_ASSERT(dof > 0.0, "Student t needs positive degrees of freedom");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * regularizedIncompleteBeta(dof / 2.0, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

double studentTQuantile(double p, double dof) {
  MB_ASSERT(p > 0.0 && p < 1.0 && dof > 0.0, "t quantile out of its domain");
  if (p < 0.5) return -studentTQuantile(1.0 - p, dof);
  double low = 0.0, high = 1.0;
  while (studentTCdf(high, dof) < p) high *= 2.0;
  for (int i = 0; i < 200 && high - low > 1e-12 * std::max(1.0, high); ++i) {
    const double middle = 0.5 * (low + high);
    (studentTCdf(middle, dof) < p ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

SampleStatistics describeSample(const std::vector<double>& values, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError("confidence " + std::to_string(confidence) + ": expected (0, 1)");
  const std::vector<double> x = finiteValues(values);
  SampleStatistics s;
  s.n = x.size();
  s.confidence = confidence;
  s.mean = x.empty() ? kNaN : sampleMean(x);
  s.sd = s.ci_low = s.ci_high = kNaN;
  if (x.size() < 2) return s;
  double squares = 0.0;
  for (double v : x) squares += (v - s.mean) * (v - s.mean);
  const double n = static_cast<double>(x.size());
  s.sd = std::sqrt(squares / (n - 1.0));
  const double half = studentTQuantile(0.5 + confidence / 2.0, n - 1.0) * s.sd / std::sqrt(n);
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  return s;
}

SampleStatistics pairedDifference(const std::vector<double>& a, const std::vector<double>& b,
                                  double confidence) {
  MB_ASSERT(a.size() == b.size(), "paired samples of different lengths");
  std::vector<double> differences;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) differences.push_back(a[i] - b[i]);
  return describeSample(differences, confidence);
}

double median(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace marblebot::eval
