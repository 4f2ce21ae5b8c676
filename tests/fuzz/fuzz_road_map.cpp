// libFuzzer target: the road-map reader of qlearn (learning::loadRoadMap) on arbitrary bytes.
#include "fuzz_input.h"
#include "marblebot/learning/road_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = marblebot::fuzz::writeScratch("roadmap.yaml", bytes);
  marblebot::fuzz::expectInputErrorAtMost(
      [&] { (void)marblebot::learning::roadMapToYaml(marblebot::learning::loadRoadMap(path)); });
  return 0;
}
