#pragma once
// Shared by the libFuzzer targets: the loaders read files, so each input is written to a file
// of this process's own scratch folder first (the loaders' real path, not a bytes shortcut).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "marblebot/core/error.h"

namespace marblebot::fuzz {

/// A scratch folder under the system's temporary folder, one per process.
inline const std::filesystem::path& scratchFolder() {
  static const std::filesystem::path folder = [] {
    auto path = std::filesystem::temp_directory_path() /
                ("marblebot-fuzz-" + std::to_string(static_cast<long>(getpid())));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

/// Writes `bytes` to scratchFolder()/name and returns the path.
inline std::string writeScratch(const std::string& name, std::string_view bytes) {
  const std::filesystem::path path = scratchFolder() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

/// Calls `load()`: bad input must end as InputError (exit 2 in the app). Any other exception
/// escapes and libFuzzer reports it as a crash, as it does an abort or a sanitizer finding.
template <class Load>
void expectInputErrorAtMost(Load&& load) {
  try {
    load();
  } catch (const InputError&) {
  }
}

}  // namespace marblebot::fuzz
