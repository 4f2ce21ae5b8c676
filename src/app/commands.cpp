#include "commands.h"

#include <charconv>
#include <memory>

#include "marblebot/core/error.h"

namespace marblebot::app {

Commands::Commands(CLI::App& app) {
  for (auto add : {addRunCommand, addRoomsCommand, addOpenloopCommand, addWanderCommand,
                   addQlearnCommand, addCameraCommand, addCalibrateCommand, addSweepCommand,
                   addReportCommand, addLocalizeCommand})
    subcommands_.push_back(add(app));
  CLI::App* eval =
      app.add_subcommand("eval", "The seed's experiments over seeds: tables, CSV, plots");
  eval->require_subcommand(1, 1);
  for (auto add : {addEvalStrategyCommand, addEvalControlCommand, addEvalFuzzyCommand,
                   addEvalLocalizationCommand, addEvalQlearningCommand, addEvalHoughCommand,
                   addEvalDistanceCommand, addEvalMissionCommand})
    subcommands_.push_back(add(*eval));
}

int Commands::runSelected() {
  for (const Subcommand& sub : subcommands_)
    if (sub.cli->parsed()) return sub.run();
  throw InputError("no subcommand given (see marblebot --help)");
}

}  // namespace marblebot::app
