// marblebot: the command line. Thin: parses, builds, runs, reports (DESIGN.md, the contract).
// Exit codes: 0 success; 2 bad input or usage (one line on stderr); 1 failure at run time.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "marblebot/core/error.h"

namespace {

int reportError(const char* kind, const std::string& message, int code) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n') c = ' ';
  std::cerr << "marblebot: " << kind << line << '\n';
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "marblebot: a simulator-in-the-loop robot stack that finds marbles in an indoor map"};
  const std::string version = std::string("marblebot ") + MARBLEBOT_VERSION;
  app.set_version_flag("--version", version);
  app.require_subcommand(1, 1);
  app.fallthrough(false);
  marblebot::app::Commands commands(app);
  marblebot::app::addSeedChecks(app);
  // DESIGN.md: --help and --version everywhere.
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    sub->set_version_flag("--version", version);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports an unknown first word only as "A subcommand is required": name it.
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string known;
      for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
        known += (known.empty() ? "" : ", ") + sub->get_name();
      return reportError("",
                         std::string("unknown subcommand '") + argv[1] + "'; expected one of " +
                             known + " (see marblebot --help)",
                         2);
    }
    return reportError("", std::string(e.what()) + " (see marblebot --help)", 2);
  }
  try {
    return commands.runSelected();
  } catch (const marblebot::InputError& e) {
    return reportError("", e.what(), 2);
  } catch (const marblebot::RunError& e) {
    return reportError("run failed: ", e.what(), 1);
  } catch (const std::exception& e) {
    return reportError("internal error: ", e.what(), 1);
  }
}
