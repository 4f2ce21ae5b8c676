// `marblebot eval distance`: journal A5 (marble range and bearing by distance) redone; the same
// experiment as `eval hough` (eval/hough_experiment.h), reported for range and bearing:
// distance.csv, distance.png and the table on stdout.
#include "subcommand.h"

namespace marblebot::app {

// Defined in eval_hough_command.cpp.
Subcommand addMarbleVisionEval(CLI::App& eval, const std::string& name,
                               const std::string& description);

Subcommand addEvalDistanceCommand(CLI::App& eval) {
  return addMarbleVisionEval(eval, "distance", "Marble distance estimation (journal A5)");
}

}  // namespace marblebot::app
