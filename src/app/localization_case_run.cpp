#include "localization_case_run.h"

#include "marblebot/core/error.h"
#include "marblebot/eval/localization_experiment.h"
#include "marblebot/map/distance_field.h"
#include "marblebot/report/output_directory.h"

namespace marblebot::app {

class LocalizationCaseRun {
 public:
  LocalizationCaseRun(const RunOptions& o, const PreparedRun& run)
      : field_(run.map.grid),
        observer_(o.localization_case, run.config.sim.seed, run.map.grid, field_, options(o),
                  run.config.sim.dt_s) {}
  eval::LocalizationCaseObserver& observer() { return observer_; }

 private:
  static eval::LocalizationExperimentOptions options(const RunOptions& o) {
    eval::LocalizationExperimentOptions e;
    if (o.kidnap_at_s) e.kidnap_at_s = *o.kidnap_at_s;
    return e;
  }
  DistanceField field_;
  eval::LocalizationCaseObserver observer_;
};

void LocalizationCaseRunDeleter::operator()(LocalizationCaseRun* run) const {
  delete run;
}

void checkLocalizationCase(const RunOptions& o) {
  if (o.localization_case.empty()) {
    if (o.kidnap_at_s) throw InputError("--kidnap-at: expected --localization-case kidnapped");
    return;
  }
  if (o.route != "none" || o.localization != "pf")
    throw InputError("--localization-case " + o.localization_case +
                     ": expected --route none --localization pf (the wander, the filter)");
  if (o.localization_case == "global" && !o.start.empty())
    throw InputError("--start: the global case starts at a random place; drop --start");
  if (o.kidnap_at_s && o.localization_case != "kidnapped")
    throw InputError("--kidnap-at: expected --localization-case kidnapped");
}

Pose2 localizationCaseStartFor(const RunOptions& o, const PreparedRun& run) {
  if (o.localization_case != "global") return run.start;
  const DistanceField field(run.map.grid);
  return eval::localizationCaseStart(o.localization_case, run.config.sim.seed, run.map, field,
                                     run.config.robot.radius_m);
}

LocalizationCaseHandle attachLocalizationCase(const RunOptions& o, const PreparedRun& run,
                                              RunRequest& request) {
  if (o.localization_case.empty()) return nullptr;
  LocalizationCaseHandle handle(new LocalizationCaseRun(o, run));
  eval::LocalizationCaseObserver& observer = handle->observer();
  request.observers.push_back(&observer);
  request.global_localization = o.localization_case == "global";
  request.write_extra_outputs = [&observer](const Episode& episode, const OutputDirectory& out) {
    out.writeText("localization.json", eval::localizationRunJson(observer.finish(episode)));
  };
  return handle;
}

}  // namespace marblebot::app
