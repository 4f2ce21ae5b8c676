#include "marblebot/eval/interruption.h"

#include <nlohmann/json.hpp>

namespace marblebot::eval {

void writeStatus(const OutputDirectory& out, const std::string& command, bool completed,
                 long runs_done) {
  nlohmann::ordered_json j;
  j["command"] = command;
  j["completed"] = completed;
  j["exit_reason"] = completed ? "completed" : "interrupted";
  j["runs"] = runs_done;
  out.writeText("status.json", j.dump(2) + "\n");
}

}  // namespace marblebot::eval
