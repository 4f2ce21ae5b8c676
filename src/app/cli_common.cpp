#include "cli_common.h"

#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include "marblebot/core/error.h"

namespace marblebot::app {

std::string dataDirectory() {
  if (const char* env = std::getenv("MARBLEBOT_DATA"); env && *env) return env;
  return MARBLEBOT_SOURCE_DIR;
}

std::string resolveDataPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::exists(path) || fs::path(path).is_absolute()) return path;
  const fs::path in_data = fs::path(dataDirectory()) / path;
  return fs::exists(in_data) ? in_data.string() : path;
}

LoadedMap loadMapForConfig(const std::string& path, const Config& config) {
  return loadMap(resolveDataPath(path), {config.map.resolution_m, config.map.negate,
                                         config.map.occupied_thresh, config.map.free_thresh});
}

Pose2 parsePose(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      throw InputError(flag + " " + text + ": '" + item +
                       "' is not a number; expected x,y or x,y,theta (m, m, rad)");
    }
  }
  if (values.size() != 2 && values.size() != 3)
    throw InputError(flag + " " + text + ": expected x,y or x,y,theta (m, m, rad)");
  return {values[0], values[1], values.size() == 3 ? normalizeAngle(values[2]) : 0.0};
}

namespace {

std::string checkSeedText(std::string& text) {
  unsigned long long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end)
    return "'" + text + "' is not an integer in [0, 18446744073709551615]";
  return {};
}

}  // namespace

void addSeedChecks(CLI::App& app) {
  static const CLI::Validator seed_check(checkSeedText, "");
  for (const char* name : {"--seed", "--first-seed"})
    if (CLI::Option* option = app.get_option_no_throw(name)) option->check(seed_check);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) addSeedChecks(*sub);
}

std::vector<std::string> withStatus(std::vector<std::string> files) {
  files.push_back("status.json");
  return files;
}

std::string exactNumberText(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

bool stderrIsTerminal() {
  return isatty(STDERR_FILENO) == 1;
}

}  // namespace marblebot::app
