// libFuzzer target: the map loader on a map_server YAML and its image. The input is the YAML,
// then a line "---image---", then the image bytes (written as map.png, which the seed YAMLs
// name), optionally followed by a line "---glass---" and the bytes of a glass image (issue #19:
// written as glass.png, which the glass seeds name in `glass_image`; always written, empty
// without the line, so no input sees an earlier input's file); without the image line the whole
// input is the image, loaded as a bare image map.
#include "fuzz_input.h"
#include "marblebot/map/occupancy_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "\n---image---\n";
  const std::size_t split = bytes.find(kSeparator);
  if (split == std::string_view::npos) {
    const std::string image = marblebot::fuzz::writeScratch("bare.png", bytes);
    marblebot::fuzz::expectInputErrorAtMost([&] { (void)marblebot::loadMap(image, {}); });
    return 0;
  }
  constexpr std::string_view kGlassSeparator = "\n---glass---\n";
  const std::string_view images = bytes.substr(split + kSeparator.size());
  const std::size_t glass_split = images.find(kGlassSeparator);
  marblebot::fuzz::writeScratch("map.png", images.substr(0, glass_split));
  marblebot::fuzz::writeScratch("glass.png",
                                glass_split == std::string_view::npos
                                    ? std::string_view()
                                    : images.substr(glass_split + kGlassSeparator.size()));
  const std::string yaml = marblebot::fuzz::writeScratch("map.yaml", bytes.substr(0, split));
  marblebot::fuzz::expectInputErrorAtMost([&] { (void)marblebot::loadMap(yaml, {}); });
  return 0;
}
