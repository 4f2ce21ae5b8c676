// libFuzzer target: the CARMEN log reader (readCarmenLog), as `marblebot localize` reads a log
// before it replays it: ROBOTLASER1, FLASER and TRUEPOS lines.
#include <fstream>

#include "fuzz_input.h"
#include "marblebot/localization/carmen_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = marblebot::fuzz::writeScratch("run.log", bytes);
  marblebot::fuzz::expectInputErrorAtMost([&] {
    std::ifstream in(path);
    (void)marblebot::readCarmenLog(in, path);
  });
  return 0;
}
