#include "marblebot/report/output_directory.h"

#include <filesystem>
#include <fstream>

#include "marblebot/core/error.h"

namespace marblebot {
namespace fs = std::filesystem;

std::vector<std::string> runOutputFiles() {
  return {"summary.json", "trajectory.csv", "marbles.csv", "overview.png",     "groundtruth.tum",
          "estimate.tum", "config.yaml",    "video.mp4",   "localization.json"};
}

OutputDirectory::OutputDirectory(std::string path, std::vector<std::string> owned_files)
    : path_(std::move(path)) {
  std::error_code error;
  fs::create_directories(path_, error);
  if (error || !fs::is_directory(path_))
    throw InputError(path_ + ": cannot create the output folder (" + error.message() + ")");
  for (const auto& name : owned_files) {
    fs::remove(file(name), error);
    if (error) throw RunError(file(name) + ": cannot remove the previous run's file");
  }
}

std::string OutputDirectory::file(const std::string& name) const {
  return (fs::path(path_) / name).string();
}

std::string OutputDirectory::temporaryPath(const std::string& name) const {
  const fs::path p(name);
  // Keep the extension last: image and video writers choose the format from it.
  // Appended piece by piece: GCC 12 gives a false -Wrestrict warning on "." + std::string.
  std::string hidden = ".";
  hidden += p.stem().string();
  hidden += ".partial";
  hidden += p.extension().string();
  return file(hidden);
}

void OutputDirectory::commit(const std::string& name) const {
  std::error_code error;
  fs::rename(temporaryPath(name), file(name), error);
  if (error) throw RunError(file(name) + ": cannot move into place (" + error.message() + ")");
}

void OutputDirectory::writeText(const std::string& name, const std::string& text) const {
  const std::string temporary = temporaryPath(name);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw RunError(temporary + ": write failed");
  }
  commit(name);
}

}  // namespace marblebot
