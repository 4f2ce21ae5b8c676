// marblebot-mapgen: writes the committed maps (PNG + ROS map_server YAML) deterministically.
//   marblebot-mapgen --out DIR [--only NAME]
// NAME is a map's relative name ("bigworld", "fixtures/maze") or its last part ("maze").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "map_spec.h"
#include "maps.h"
#include "render.h"

namespace fs = std::filesystem;
using marblebot::mapgen::MapSpec;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;

struct Options {
  fs::path out;
  std::optional<std::string> only;
};

void printUsage(std::ostream& os) {
  os << "usage: marblebot-mapgen --out DIR [--only NAME]\n"
        "  writes every map (NAME.png + NAME.yaml) under DIR; maps:";
  for (const MapSpec& spec : marblebot::mapgen::allMaps()) os << ' ' << spec.name;
  os << '\n';
}

// Returns nullopt after printing one line on stderr when the arguments are not usable.
std::optional<Options> parseArgs(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--out" && has_value) {
      options.out = argv[++i];
    } else if (arg == "--only" && has_value) {
      options.only = argv[++i];
    } else {
      std::cerr << "marblebot-mapgen: unexpected argument '" << arg
                << "' (expected --out DIR [--only NAME]; see --help)\n";
      return std::nullopt;
    }
  }
  if (options.out.empty()) {
    std::cerr << "marblebot-mapgen: missing --out DIR\n";
    return std::nullopt;
  }
  return options;
}

bool nameMatches(const MapSpec& spec, const std::string& wanted) {
  return spec.name == wanted || fs::path(spec.name).filename().string() == wanted;
}

// Shortest fixed-point text with at most 5 decimals and at least one ("0.05", "27.5", "0.0"),
// so the YAML text never depends on locale or printf's %g choices.
std::string formatNumber(double value) {
  if (std::abs(value) < 5e-6) value = 0.0;  // no "-0.0"
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.5f", value);
  std::string text = buffer;
  while (text.back() == '0' && text[text.size() - 2] != '.') text.pop_back();
  return text;
}

std::string yamlText(const MapSpec& spec) {
  const std::string image = fs::path(spec.name).filename().string() + ".png";
  return "image: " + image + "\n" + "resolution: " + formatNumber(marblebot::mapgen::kResolution) +
         "\n" +
         "origin: [0.0, 0.0, 0.0]\n"
         "negate: 0\n"
         "occupied_thresh: 0.65\n"
         "free_thresh: 0.196\n"
         "start: [" +
         formatNumber(spec.start.x) + ", " + formatNumber(spec.start.y) + ", " +
         formatNumber(spec.start.theta) + "]\n";
}

bool writeMap(const MapSpec& spec, const fs::path& out_dir) {
  const fs::path base = out_dir / spec.name;
  std::error_code ec;
  fs::create_directories(base.parent_path(), ec);
  if (ec) {
    std::cerr << "marblebot-mapgen: cannot create " << base.parent_path() << ": " << ec.message()
              << '\n';
    return false;
  }
  const cv::Mat image = marblebot::mapgen::renderMap(spec);
  // Maximum zlib compression keeps the committed files small; output is still deterministic.
  const std::vector<int> png_params{cv::IMWRITE_PNG_COMPRESSION, 9};
  const fs::path png = fs::path(base).replace_extension(".png");
  if (!cv::imwrite(png.string(), image, png_params)) {
    std::cerr << "marblebot-mapgen: cannot write " << png << '\n';
    return false;
  }
  const fs::path yaml = fs::path(base).replace_extension(".yaml");
  std::ofstream file(yaml, std::ios::binary);
  file << yamlText(spec);
  if (!file) {
    std::cerr << "marblebot-mapgen: cannot write " << yaml << '\n';
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      printUsage(std::cout);
      return kExitOk;
    }
  }
  const std::optional<Options> options = parseArgs(argc, argv);
  if (!options) return kExitUsage;

  int written = 0;
  for (const MapSpec& spec : marblebot::mapgen::allMaps()) {
    if (options->only && !nameMatches(spec, *options->only)) continue;
    if (!writeMap(spec, options->out)) return kExitRuntime;
    ++written;
  }
  if (written == 0) {
    std::cerr << "marblebot-mapgen: no map named '" << *options->only << "' (see --help)\n";
    return kExitUsage;
  }
  return kExitOk;
}
