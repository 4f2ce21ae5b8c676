// libFuzzer target: the config reader (loadConfig) on arbitrary YAML bytes, and the same bytes
// as one --set override. Any escape other than InputError, any crash or sanitizer report is a
// finding.
#include "fuzz_input.h"
#include "marblebot/core/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = marblebot::fuzz::writeScratch("config.yaml", bytes);
  marblebot::fuzz::expectInputErrorAtMost([&] {
    const marblebot::Config config = marblebot::loadConfig(path);
    marblebot::validateConfig(config);
    (void)marblebot::configToYaml(config);
  });
  marblebot::fuzz::expectInputErrorAtMost(
      [&] { (void)marblebot::loadConfig("", {"lidar.beams=" + std::string(bytes)}); });
  return 0;
}
