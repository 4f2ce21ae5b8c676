#pragma once
// The subcommands of marblebot. Each <name>_command.cpp defines one add...Command function:
// it registers the subcommand's options on the CLI11 app and returns what to run when the
// user chose it. commands.cpp lists them all; not_yet_built.cpp holds the ones whose module
// has not landed (they exit 2 naming the issue).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace marblebot::app {

struct Subcommand {
  CLI::App* cli = nullptr;
  std::function<int()> run;  ///< returns the exit code; throws InputError / RunError
};

Subcommand addRunCommand(CLI::App& app);
Subcommand addRoomsCommand(CLI::App& app);      // issue #3
Subcommand addOpenloopCommand(CLI::App& app);   // issue #4
Subcommand addWanderCommand(CLI::App& app);     // issue #4
Subcommand addQlearnCommand(CLI::App& app);     // issue #6
Subcommand addCameraCommand(CLI::App& app);     // issue #7
Subcommand addCalibrateCommand(CLI::App& app);  // issue #7
Subcommand addSweepCommand(CLI::App& app);      // issue #15
Subcommand addReportCommand(CLI::App& app);     // issue #15
Subcommand addLocalizeCommand(CLI::App& app);   // issue #19

// `marblebot eval NAME`: one function per experiment, given the `eval` subcommand.
Subcommand addEvalStrategyCommand(CLI::App& eval);      // issue #3
Subcommand addEvalControlCommand(CLI::App& eval);       // issue #4
Subcommand addEvalFuzzyCommand(CLI::App& eval);         // issue #4
Subcommand addEvalLocalizationCommand(CLI::App& eval);  // issue #5
Subcommand addEvalQlearningCommand(CLI::App& eval);     // issue #6
Subcommand addEvalHoughCommand(CLI::App& eval);         // issue #7
Subcommand addEvalDistanceCommand(CLI::App& eval);      // issue #7
Subcommand addEvalMissionCommand(CLI::App& eval);       // issue #8

}  // namespace marblebot::app
