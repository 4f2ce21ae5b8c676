#pragma once
// Statistics over seeds for sweeps and their reports (issue #15): the mean, the sample standard
// deviation and a Student t confidence interval of a sample, and the paired difference of two
// variants run on the same seeds (the same maps and seeds give the same worlds, so the
// difference of each pair removes the seed's own luck: a tighter interval than two
// independent ones).
//
// Sources: the t interval mean +- t_{(1+c)/2, n-1} s / sqrt(n) and the paired t interval on
// the differences d_i = a_i - b_i are the textbook ones (e.g. Montgomery & Runger, Applied
// Statistics and Probability for Engineers, sections 8.2 and 10.4). The t quantile inverts the
// t distribution's CDF, written with the regularised incomplete beta function I_x(a, b)
// (Abramowitz & Stegun 26.7.1), evaluated by its continued fraction (A&S 26.5.8, with Lentz's
// method as in Numerical Recipes, 6.4).
#include <cstddef>
#include <vector>

namespace marblebot::eval {

/// A sample's summary: n values (non-finite ones are left out), their mean, sample standard
/// deviation (n - 1 in the denominator) and the confidence interval of the mean. With one
/// value sd and the interval are NaN; with none the mean is NaN too.
struct SampleStatistics {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
  double confidence = 0.95;
  /// Half the interval's width (NaN when there is no interval).
  double halfWidth() const { return (ci_high - ci_low) / 2.0; }
};

/// Regularised incomplete beta function I_x(a, b), x in [0, 1], a, b > 0.
double regularizedIncompleteBeta(double a, double b, double x);
/// P(T <= t) for Student's t distribution with `dof` > 0 degrees of freedom.
double studentTCdf(double t, double dof);
/// The p-quantile of Student's t with `dof` > 0 degrees of freedom, p in (0, 1); accurate to
/// about 1e-10 (bisection on the CDF).
double studentTQuantile(double p, double dof);

/// Mean, standard deviation and the t interval at `confidence` (in (0, 1)) of the finite values.
SampleStatistics describeSample(const std::vector<double>& values, double confidence = 0.95);
/// The median of the finite values (the mean of the middle two for an even count); NaN when
/// there are none.
double median(std::vector<double> values);
/// The same of the differences a[i] - b[i] over the pairs where both are finite; a and b must
/// have the same length (pairs by index: the same map and seed).
SampleStatistics pairedDifference(const std::vector<double>& a, const std::vector<double>& b,
                                  double confidence = 0.95);

}  // namespace marblebot::eval
