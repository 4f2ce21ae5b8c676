#include "marble_ledger.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace marblebot::mission_detail {

MarbleLedger::MarbleLedger(int fetch_min_observations)
    : fetch_min_observations_(fetch_min_observations) {}

void MarbleLedger::track(const std::vector<MappedMarble>& mapped) {
  if (mapped.size() <= tasks_.size()) return;
  tasks_.resize(mapped.size(), MarbleTask::kPending);
  done_observations_.resize(mapped.size(), 0);
  round_votes_.resize(mapped.size());
}

void MarbleLedger::reject(int marble) {
  tasks_[static_cast<std::size_t>(marble)] = MarbleTask::kRejected;
}

int MarbleLedger::addUnround(int marble) {
  RoundVotes& votes = round_votes_[static_cast<std::size_t>(marble)];
  ++votes.unround;
  return ++votes.unround_streak;
}

void MarbleLedger::round(int marble, bool tight, bool leak) {
  RoundVotes& votes = round_votes_[static_cast<std::size_t>(marble)];
  votes.unround_streak = leak ? std::max(0, votes.unround_streak - 1) : 0;
  ++votes.round;
  votes.tight_round += tight ? 1 : 0;
}

bool MarbleLedger::judgedRound(std::size_t marble, bool by_tight_majority) const {
  if (marble >= round_votes_.size()) return false;
  const RoundVotes& votes = round_votes_[marble];
  if (!by_tight_majority) return votes.round > 0;
  return votes.tight_round >= 2 && votes.tight_round > votes.unround;
}

bool MarbleLedger::doubted(std::size_t marble) const {
  if (marble >= round_votes_.size()) return false;
  const RoundVotes& votes = round_votes_[marble];
  return votes.unround >= 2 && votes.unround > votes.tight_round;
}

MarbleTask MarbleLedger::task(std::size_t marble) const {
  return marble < tasks_.size() ? tasks_[marble] : MarbleTask::kPending;
}

int MarbleLedger::nearestFetchable(const std::vector<MappedMarble>& mapped, Point2 at,
                                   double radius_m, bool anywhere) const {
  return nearestPending(mapped, at, anywhere ? std::numeric_limits<double>::infinity() : radius_m,
                        fetch_min_observations_);
}

int MarbleLedger::nearestSeen(const std::vector<MappedMarble>& mapped, Point2 at,
                              int min_observations) const {
  return nearestPending(mapped, at, std::numeric_limits<double>::infinity(), min_observations);
}

int MarbleLedger::nearestPending(const std::vector<MappedMarble>& mapped, Point2 at,
                                 double radius_m, int min_observations) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < mapped.size(); ++i) {
    if (task(i) != MarbleTask::kPending || mapped[i].observations < min_observations) continue;
    const double d = std::hypot(mapped[i].position.x - at.x, mapped[i].position.y - at.y);
    if (d > radius_m) continue;
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

std::vector<int> MarbleLedger::fetchable(const std::vector<MappedMarble>& mapped) const {
  std::vector<int> worth;
  for (std::size_t i = 0; i < mapped.size(); ++i)
    if (isFetchable(mapped, i)) worth.push_back(static_cast<int>(i));
  return worth;
}

bool MarbleLedger::isFetchable(const std::vector<MappedMarble>& mapped, std::size_t i) const {
  return task(i) == MarbleTask::kPending && mapped[i].observations >= fetch_min_observations_;
}

int MarbleLedger::collectorMatch(const std::vector<MappedMarble>& mapped, Point2 at,
                                 double reach_m) const {
  int best = -1;
  double best_d = reach_m;
  for (std::size_t i = 0; i < mapped.size(); ++i) {
    const double d = std::hypot(mapped[i].position.x - at.x, mapped[i].position.y - at.y);
    if (task(i) == MarbleTask::kPending && d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

std::vector<Point2> MarbleLedger::pendingPositions(const std::vector<MappedMarble>& mapped) const {
  std::vector<Point2> positions;
  for (std::size_t i = 0; i < mapped.size(); ++i)
    if (task(i) == MarbleTask::kPending) positions.push_back(mapped[i].position);
  return positions;
}

void MarbleLedger::markDone(const std::vector<MappedMarble>& mapped, int marble) {
  track(mapped);
  tasks_[marble] = MarbleTask::kDone;
  done_observations_[marble] = mapped[marble].observations;
}

void MarbleLedger::giveUp(int marble) {
  if (static_cast<std::size_t>(marble) >= tasks_.size()) {
    tasks_.resize(marble + 1, MarbleTask::kPending);
    done_observations_.resize(marble + 1, 0);
  }
  tasks_[marble] = MarbleTask::kGivenUp;
}

void MarbleLedger::reopen(int marble) {
  if (static_cast<std::size_t>(marble) < tasks_.size() && tasks_[marble] == MarbleTask::kGivenUp)
    tasks_[marble] = MarbleTask::kPending;
}

std::vector<int> MarbleLedger::reopenSeenAgain(const std::vector<MappedMarble>& mapped) {
  track(mapped);
  std::vector<int> reopened;
  for (std::size_t i = 0; i < mapped.size(); ++i)
    if (tasks_[i] == MarbleTask::kDone &&
        mapped[i].observations >= done_observations_[i] + fetch_min_observations_ + 1) {
      tasks_[i] = MarbleTask::kPending;
      reopened.push_back(static_cast<int>(i));
    }
  return reopened;
}

}  // namespace marblebot::mission_detail
