// Subcommands whose module has not landed yet. When a module lands, its issue deletes the
// function here and defines it in its own <name>_command.cpp.
#include "marblebot/core/error.h"
#include "subcommand.h"

namespace marblebot::app {

Subcommand notYetBuilt(CLI::App& parent, const std::string& name, const std::string& description,
                       const std::string& issue) {
  CLI::App* sub = parent.add_subcommand(name, description + " (not built yet)");
  sub->allow_extras();
  const std::string full_name =
      parent.get_parent() ? parent.get_name() + " " + name : name;  // e.g. "eval strategy"
  return {sub, [full_name, issue]() -> int {
            throw InputError("marblebot " + full_name + ": not built yet (issue " + issue + ")");
          }};
}

Subcommand addRoomsCommand(CLI::App& app) {
  return notYetBuilt(app, "rooms", "Decomposition, nodes, coverage and route for a map", "#3");
}
Subcommand addOpenloopCommand(CLI::App& app) {
  return notYetBuilt(app, "openloop", "Run a script of timed commands: commanded vs achieved",
                     "#4");
}
Subcommand addWanderCommand(CLI::App& app) {
  return notYetBuilt(app, "wander", "Fuzzy obstacle avoidance alone, no goal", "#4");
}
Subcommand addQlearnCommand(CLI::App& app) {
  return notYetBuilt(app, "qlearn", "Train and evaluate Q-learning on a road map", "#6");
}
Subcommand addCameraCommand(CLI::App& app) {
  return notYetBuilt(app, "camera", "Render one camera frame with marble projections", "#7");
}
Subcommand addCalibrateCommand(CLI::App& app) {
  return notYetBuilt(app, "calibrate", "Calibrate the camera from rendered checkerboards", "#7");
}
Subcommand addEvalStrategyCommand(CLI::App& eval) {
  return notYetBuilt(eval, "strategy", "Route strategies over start positions (journal A1)", "#3");
}
Subcommand addEvalControlCommand(CLI::App& eval) {
  return notYetBuilt(eval, "control", "Open-loop control accuracy (journal A2)", "#4");
}
Subcommand addEvalFuzzyCommand(CLI::App& eval) {
  return notYetBuilt(eval, "fuzzy", "Fuzzy avoidance rule bases (journal A7)", "#4");
}
Subcommand addEvalLocalizationCommand(CLI::App& eval) {
  return notYetBuilt(eval, "localization", "Particle filter vs odometry (journal A3)", "#5");
}
Subcommand addEvalQlearningCommand(CLI::App& eval) {
  return notYetBuilt(eval, "qlearning", "Q-learning parameter sweep (journal A6)", "#6");
}
Subcommand addEvalHoughCommand(CLI::App& eval) {
  return notYetBuilt(eval, "hough", "Marble detection by distance (journal A4)", "#7");
}
Subcommand addEvalDistanceCommand(CLI::App& eval) {
  return notYetBuilt(eval, "distance", "Marble distance estimation (journal A5)", "#7");
}
Subcommand addEvalMissionCommand(CLI::App& eval) {
  return notYetBuilt(eval, "mission", "The whole mission over seeds and toggles", "#8");
}

}  // namespace marblebot::app
