// libFuzzer target: the open-loop script reader (loadOpenLoopScript) and the planning of what it
// read with the default robot, as `marblebot openloop` does before it drives.
#include "fuzz_input.h"
#include "marblebot/control/open_loop.h"
#include "marblebot/core/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = marblebot::fuzz::writeScratch("script.yaml", bytes);
  marblebot::fuzz::expectInputErrorAtMost([&] {
    const std::vector<marblebot::TimedCommand> commands = marblebot::loadOpenLoopScript(path);
    const marblebot::Config config;
    const marblebot::OpenLoopPlanner planner(config.robot, config.motor, config.sim.dt_s,
                                             config.control.settle_s);
    for (const marblebot::TimedCommand& c : commands)
      (void)planner.plan(c, marblebot::ProfileShape::kShaped);
  });
  return 0;
}
