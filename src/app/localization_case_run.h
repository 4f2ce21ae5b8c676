#pragma once
// `run --localization-case CASE`: one case of `eval localization` as a run of its own (issue
// #15): the reactive wander with the particle filter, the case's start (global: a random place,
// the filter not told), the kidnapping, and localization.json beside the run's files.
#include <memory>

#include "commands.h"
#include "marblebot/runner/run.h"

namespace marblebot::app {

/// Throws InputError when the case, --kidnap-at or the options around them do not fit.
void checkLocalizationCase(const RunOptions& options);

/// The case's start: the usual one, or for "global" a random free place drawn from the seed.
Pose2 localizationCaseStartFor(const RunOptions& options, const PreparedRun& run);

class LocalizationCaseRun;
struct LocalizationCaseRunDeleter {
  void operator()(LocalizationCaseRun* run) const;
};
using LocalizationCaseHandle = std::unique_ptr<LocalizationCaseRun, LocalizationCaseRunDeleter>;

/// Adds the case's observer, start and outputs to `request` (nothing without a case); the
/// handle must outlive the run.
LocalizationCaseHandle attachLocalizationCase(const RunOptions& options, const PreparedRun& run,
                                              RunRequest& request);

}  // namespace marblebot::app
