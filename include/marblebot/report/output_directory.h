#pragma once
// A run's output folder. Files are written under temporary names and renamed into place, and
// summary.json, the marker of a finished run, is removed first when a run starts and written
// last, so a folder never mixes two runs' files nor looks finished when it is not.
#include <string>
#include <vector>

namespace marblebot {

class OutputDirectory {
 public:
  /// Creates `path` if needed and removes the files a previous run left there (only the names
  /// in `owned_files`, summary.json first). Throws InputError if the folder cannot be made.
  OutputDirectory(std::string path, std::vector<std::string> owned_files);

  const std::string& path() const { return path_; }
  /// Full path of a file in the folder.
  std::string file(const std::string& name) const;
  /// Writes text atomically: to a temporary file, flushed, then renamed over `name`.
  void writeText(const std::string& name, const std::string& text) const;
  /// A temporary path for `name` (for writers that need a path, e.g. images) and its commit.
  std::string temporaryPath(const std::string& name) const;
  void commit(const std::string& name) const;

 private:
  std::string path_;
};

/// The files `marblebot run` writes (DESIGN.md), summary.json first.
std::vector<std::string> runOutputFiles();

}  // namespace marblebot
