#pragma once
// The mission's account of the mapped marbles (private to the mission library): per marble of
// the robot's marble map whether it is still to fetch, counted collected, or given up; how
// often it had been seen when counted collected (a marble the camera keeps seeing after that is
// still there, and is reopened); which pending marble is worth fetching next; which one the
// collector's report is about; and where the pending ones are (the avoidance gate masks them).
// Marbles are the map's indices; the map only grows, and a marble the ledger has not yet been
// told of (track()) counts as pending.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "marblebot/core/pose.h"
#include "marblebot/vision/marble_map.h"

namespace marblebot::mission_detail {

enum class MarbleTask { kPending, kDone, kGivenUp, kRejected };

class MarbleLedger {
 public:
  /// fetch_min_observations: detections before a marble is worth fetching (>= 1).
  explicit MarbleLedger(int fetch_min_observations);

  /// Follows the map's growth: new marbles are pending.
  void track(const std::vector<MappedMarble>& mapped);
  MarbleTask task(std::size_t marble) const;

  /// The pending marble seen at least fetch_min_observations times nearest `at` (world m),
  /// within radius_m unless `anywhere`; -1 when none.
  int nearestFetchable(const std::vector<MappedMarble>& mapped, Point2 at, double radius_m,
                       bool anywhere) const;
  /// The pending marble seen at least min_observations times nearest `at`; -1 when none.
  int nearestSeen(const std::vector<MappedMarble>& mapped, Point2 at, int min_observations) const;
  /// The pending marbles seen at least fetch_min_observations times, in map order.
  std::vector<int> fetchable(const std::vector<MappedMarble>& mapped) const;
  /// The pending marble nearest `at` closer than reach_m (the collector's report); -1 if none.
  int collectorMatch(const std::vector<MappedMarble>& mapped, Point2 at, double reach_m) const;
  /// Positions of the pending marbles (world m), in map order.
  std::vector<Point2> pendingPositions(const std::vector<MappedMarble>& mapped) const;

  /// Counted collected, remembering how often it had been seen.
  void markDone(const std::vector<MappedMarble>& mapped, int marble);
  void giveUp(int marble);
  /// Not a marble (mission.reject_unround_marbles): never pending again.
  void reject(int marble);
  /// One more scan in a row on which the marble's lidar returns were not round (returns how
  /// many), or a round one: the count starts over, or with `leak` goes down by one (a red box
  /// seen at a corner looks round now and then). `tight`: the returns' circle fitted them
  /// closely (mission.round_fit_max_rms_m).
  int addUnround(int marble);
  void round(int marble, bool tight, bool leak);
  /// Whether the marble's returns were round on some scan, or with `by_tight_majority` on at
  /// least two scans with a close fit and on more such scans than not round.
  bool judgedRound(std::size_t marble, bool by_tight_majority) const;
  /// Whether the marble's returns were not round on at least two scans and on more scans than
  /// they were round closely (mission.unmask_doubted_goal).
  bool doubted(std::size_t marble) const;
  /// A marble given up is pending again.
  void reopen(int marble);
  /// Marbles counted collected that have been seen fetch_min_observations + 1 more times since
  /// become pending again; returns them in map order.
  std::vector<int> reopenSeenAgain(const std::vector<MappedMarble>& mapped);

 private:
  bool isFetchable(const std::vector<MappedMarble>& mapped, std::size_t marble) const;
  /// The pending marble seen at least min_observations times nearest `at` within radius_m.
  int nearestPending(const std::vector<MappedMarble>& mapped, Point2 at, double radius_m,
                     int min_observations) const;
  int fetch_min_observations_;
  std::vector<MarbleTask> tasks_;
  std::vector<int> done_observations_;  // per marble: its observations when counted done
  struct RoundVotes {
    int unround_streak = 0;  ///< scans in a row (or net, with leak) the returns were not round
    int unround = 0;         ///< scans the returns were not round
    int round = 0;           ///< scans they were
    int tight_round = 0;     ///< ... with a close fit
  };
  std::vector<RoundVotes> round_votes_;  // per marble
};

}  // namespace marblebot::mission_detail
