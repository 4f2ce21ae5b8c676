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

Subcommand addEvalMissionCommand(CLI::App& eval) {
  return notYetBuilt(eval, "mission", "The whole mission over seeds and toggles", "#8");
}

}  // namespace marblebot::app
