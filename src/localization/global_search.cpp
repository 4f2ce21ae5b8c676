// The global search (see global_search.h; sources and departures in monte_carlo_localizer.h).
#include "global_search.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "marblebot/map/distance_field.h"

namespace marblebot::localization_detail {

GlobalSearch::GlobalSearch(const OccupancyGrid& grid, const DistanceField& distance,
                           const LocalizationOptions& options, const ScanFit& fit)
    : grid_(grid), options_(options), fit_(fit), cols_(grid.cols()) {
  const int rows = grid.rows();
  if (cols_ == 0 || rows == 0) return;
  auto sampled = [&](int col, int row) {
    return grid.isFree({col, row}) && distance.at({col, row}) >= options_.free_space_clearance_m;
  };
  std::size_t count = 0;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols_; ++col) count += sampled(col, row);
  free_cells_.reserve(count);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols_; ++col)
      if (sampled(col, row)) free_cells_.push_back(static_cast<std::uint32_t>(row * cols_ + col));
}

// The centre of the cell with row-major index `index`.
Point2 GlobalSearch::cellCentre(std::uint32_t index) const {
  const int col = static_cast<int>(index % static_cast<std::uint32_t>(cols_));
  const int row = static_cast<int>(index / static_cast<std::uint32_t>(cols_));
  return grid_.cellCentre({col, row});
}

Pose2 GlobalSearch::randomFreePose(RandomStream& random) const {
  const Point2 cell = cellCentre(free_cells_[random.uniformIndex(free_cells_.size())]);
  const double h = 0.5 * grid_.resolution();
  return {cell.x + random.uniform(-h, h), cell.y + random.uniform(-h, h),
          normalizeAngle(random.uniform(-kPi, kPi))};
}

// Whether `p` lies in a cell randomFreePose samples (free_cells_ is sorted, being built in
// row-major order).
bool GlobalSearch::inSampledFreeSpace(Point2 p) const {
  const CellIndex cell = grid_.worldToCell(p);
  if (!grid_.contains(cell)) return false;
  const auto index = static_cast<std::uint32_t>(cell.row * cols_ + cell.col);
  return std::binary_search(free_cells_.begin(), free_cells_.end(), index);
}

// A relocalization's local proposal: a random one of `near` moved uniformly within the disc of
// relocalize_local_radius_m and turned uniformly within relocalize_local_heading_deg; nothing
// when that lands outside the sampled free space.
std::optional<Pose2> GlobalSearch::poseNear(const std::vector<Pose2>& near,
                                            RandomStream& random) const {
  const Pose2& p = near[random.uniformIndex(near.size())];
  const double r = options_.relocalize_local_radius_m * std::sqrt(random.uniform01());
  const double bearing = random.uniform(-kPi, kPi);
  const double turn = degToRad(options_.relocalize_local_heading_deg);
  const Pose2 q{p.x + r * std::cos(bearing), p.y + r * std::sin(bearing),
                normalizeAngle(p.theta + random.uniform(-turn, turn))};
  if (!inSampledFreeSpace({q.x, q.y})) return std::nullopt;
  return q;
}

void GlobalSearch::selectCoarseBeams() {
  const auto stride = static_cast<std::size_t>(options_.global_coarse_stride);
  const std::vector<float>& beam_x = fit_.beamX();
  const std::vector<float>& beam_y = fit_.beamY();
  coarse_x_.clear();
  coarse_y_.clear();
  for (std::size_t b = 0; b < beam_x.size(); b += stride) {
    coarse_x_.push_back(beam_x[b]);
    coarse_y_.push_back(beam_y[b]);
  }
}

// Coarse to fine: every one of global_candidates uniform free poses is scored on every
// global_coarse_stride-th beam of the wide field, the best global_shortlist_factor * keep of
// them again on all beams (the coarse score ranks well enough to shortlist, at a quarter of the
// cost: so 4x the candidates in the same time); returns the best `keep`, in no particular order.
// The wide field is what makes a candidate 0.3 m / 10 deg off the truth rank above look-alike
// places, so a few million candidates cover a floor.
// `near` (a relocalization's current particles) adds relocalize_local_candidates poses near
// them to the uniform ones, ranked with them alike.
std::vector<GlobalSearch::Candidate> GlobalSearch::shortlistCandidates(
    std::size_t keep, std::size_t reserve_extra, const std::vector<Pose2>& near,
    RandomStream& random) {
  selectCoarseBeams();
  const std::size_t shortlist = static_cast<std::size_t>(options_.global_shortlist_factor) * keep;
  std::vector<Candidate> best;
  best.reserve(2 * shortlist + reserve_extra + 1);
  auto by_score = [](const auto& a, const auto& b) { return a.first > b.first; };
  // Keeps the best n (nth_element: the order within them is the algorithm's, but fixed).
  auto trim = [&](std::size_t n) {
    if (best.size() <= n) return;
    std::nth_element(best.begin(), best.begin() + static_cast<std::ptrdiff_t>(n), best.end(),
                     by_score);
    best.resize(n);
  };
  // The buffer of 2 x shortlist amortises the trims; it is not a parameter of the search.
  auto consider = [&](const Pose2& p) {
    best.emplace_back(fit_.wideScore(coarse_x_, coarse_y_, p), p);
    if (best.size() >= 2 * shortlist) trim(shortlist);
  };
  for (int i = 0; i < options_.global_candidates; ++i) consider(randomFreePose(random));
  if (!near.empty())
    for (int i = 0; i < options_.relocalize_local_candidates; ++i)
      if (const std::optional<Pose2> p = poseNear(near, random)) consider(*p);
  trim(shortlist);
  for (auto& candidate : best) candidate.first = fit_.wideScore(candidate.second);
  trim(keep);
  return best;
}

// Global start (see the header): the shortlist's survivors climb each to its best fit; their
// narrow-field scores are this update's measurement.
void GlobalSearch::search(ParticleSet& set, bool keep_current, RandomStream& random) {
  // A relocalization keeps the current particles beside the candidates, with half the prior
  // weight (relocalize_candidate_share): a poor fit is as likely to come from the world
  // differing from the map (a crowd of unmapped marbles around the robot) as from a wrong pose.
  // Ranked among the candidates, the current pose, its fit spoilt by the marbles, lost its
  // place to look-alikes that explained more beams, and the robot drove on a pose metres off
  // (issue #5, --vision off).
  std::vector<Pose2> current;
  if (keep_current) current = set.poses;
  const std::size_t max_n = static_cast<std::size_t>(options_.max_particles);
  const std::size_t keep = max_n > current.size() ? max_n - current.size() : 1;
  std::vector<Candidate> best = shortlistCandidates(keep, set.size(), current, random);
  // Each survivor climbs to the best fit nearby, so that every place is judged by how well it
  // can explain the scan, not by how near its luckiest random candidate happened to land
  // (with 2M candidates over bigworld the nearest is often 0.2 m / 5 deg off, and the true
  // room lost to a look-alike whose candidate landed closer: issue #5, seeds 29 and 30).
  for (auto& candidate : best) {
    candidate.second = climb(candidate.second);
    candidate.first = fit_.score(candidate.second);
  }
  set.poses.clear();
  set.scores.clear();
  for (const auto& candidate : best) {
    set.poses.push_back(candidate.second);
    set.scores.push_back(candidate.first);
  }
  const double candidate_share = current.empty() ? 1.0 : options_.relocalize_candidate_share;
  set.weights.assign(set.poses.size(), candidate_share / static_cast<double>(set.poses.size()));
  for (const Pose2& p : current) {
    set.poses.push_back(p);
    set.scores.push_back(fit_.score(p));
    set.weights.push_back((1.0 - candidate_share) / static_cast<double>(current.size()));
  }
}

// Coordinate ascent on the scan's fit: climb_levels steps from climb_step_m, each half the
// one before (defaults: 0.2 .. 0.025 m in x and y and 4 .. 0.5 deg in heading), on the wide
// field for the coarse steps (its basin reaches 0.3 m) and on the narrow field for the fine
// ones (up to climb_fine_step_m). Halving is exact in binary floating point.
Pose2 GlobalSearch::climb(Pose2 p) const {
  double step = options_.climb_step_m;
  for (int level = 0; level < options_.climb_levels; ++level, step *= 0.5) {
    const bool fine = step <= options_.climb_fine_step_m;
    auto fit = [&](const Pose2& q) { return fine ? fit_.score(q) : fit_.wideScore(q); };
    double best = fit(p);
    const double turn = step * options_.climb_turn_rad_per_m;
    for (int k = 0; k < options_.climb_max_moves; ++k) {
      bool moved = false;
      const Pose2 moves[] = {{p.x + step, p.y, p.theta},
                             {p.x - step, p.y, p.theta},
                             {p.x, p.y + step, p.theta},
                             {p.x, p.y - step, p.theta},
                             {p.x, p.y, normalizeAngle(p.theta + turn)},
                             {p.x, p.y, normalizeAngle(p.theta - turn)}};
      for (const Pose2& q : moves) {
        const double f = fit(q);
        if (f > best) best = f, p = q, moved = true;
      }
      if (!moved) break;
    }
  }
  return p;
}

Pose2 GlobalSearch::bestOfRandomPoses(RandomStream& random) const {
  Pose2 best = randomFreePose(random);
  double best_score = fit_.wideScore(best);
  for (int k = 1; k < options_.recovery_candidates; ++k) {
    const Pose2 p = randomFreePose(random);
    const double s = fit_.wideScore(p);
    if (s > best_score) {
      best = p;
      best_score = s;
    }
  }
  return climb(best);  // weighed on the narrow field next: it must sit on its local best fit
}

}  // namespace marblebot::localization_detail
