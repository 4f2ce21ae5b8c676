#include "marblebot/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace marblebot::eval {

double rms(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(fraction * values.size()) - 1;
  const std::size_t i = static_cast<std::size_t>(std::clamp<double>(rank, 0.0, values.size() - 1));
  return values[i];
}

float nthSmallest(std::vector<float> values, std::size_t k) {
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

double convergenceTime(const std::vector<ErrorSample>& samples, double from_s, bool check_heading,
                       const ConvergenceBound& bound) {
  double candidate = -1.0;
  for (const ErrorSample& e : samples) {
    if (e.t_s < from_s) continue;
    const bool ok =
        e.pf_m <= bound.position_m && (!check_heading || e.pf_heading_deg <= bound.heading_deg);
    if (!ok) {
      candidate = -1.0;
    } else if (candidate < 0.0) {
      candidate = e.t_s;
    } else if (e.t_s - candidate >= bound.hold_s) {
      return candidate - from_s;
    }
  }
  return candidate >= 0.0 ? candidate - from_s : -1.0;
}

CoverageCounter::CoverageCounter(const OccupancyGrid& grid, const FreeRegions& regions,
                                 double radius_m)
    : grid_(grid), regions_(regions), radius_m_(radius_m) {
  covered_.assign(regions_.label.size(), 0);
  for (int label : regions_.label) reachable_ += label == regions_.largest;
}

int CoverageCounter::cover(Point2 p) {
  const CellIndex centre = grid_.worldToCell(p);
  const double res = grid_.resolution();
  const int r = static_cast<int>(std::ceil(radius_m_ / res));
  int added = 0;
  for (int dr = -r; dr <= r; ++dr)
    for (int dc = -r; dc <= r; ++dc) {
      const CellIndex c{centre.col + dc, centre.row + dr};
      if (!grid_.contains(c) || (dr * dr + dc * dc) * res * res > radius_m_ * radius_m_) continue;
      const std::size_t i = static_cast<std::size_t>(c.row) * grid_.cols() + c.col;
      if (regions_.label[i] != regions_.largest || covered_[i]) continue;
      covered_[i] = 1;
      ++added;
    }
  covered_count_ += added;
  return added;
}

double CoverageCounter::share() const {
  return reachable_ ? double(covered_count_) / reachable_ : 0.0;
}

void StuckCounter::add(Point2 p) {
  recent_.push_back(p);
  if (recent_.size() > window_ + 1) recent_.pop_front();
  if (recent_.size() != window_ + 1) return;
  ++judged_;
  stuck_ += distance(recent_.front(), recent_.back()) < distance_m_;
}

}  // namespace marblebot::eval
