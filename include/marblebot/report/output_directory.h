#pragma once
// A command's output folder and its side files, written so that a run never destroys what it
// did not make (DESIGN.md, the user-facing contract):
//  - The folder is locked (flock on `.NAME.lock` beside it): a second writer into the same
//    folder is refused with InputError (exit 2), never mixed with the first.
//  - Everything is written into a fresh temporary folder beside it (`.NAME.partial-<pid>-<hex>`)
//    and swapped in by publish(): summary.json of the previous run is removed first, the files
//    of this run are renamed into place, summary.json last. Files in the folder that this kind
//    of command does not own are left alone. Without publish() (a failed run) the temporary
//    folder is removed and the previous outputs stay as they were.
//  - The constructor checks, before anything is simulated, that the folder can be made and
//    written (a path under /proc, a read-only folder or a file in the way: InputError).
// Not thread-safe; one object per folder per process.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace marblebot {

class OutputDirectory {
 public:
  /// Locks `path`, makes the temporary folder beside it and probes that both can be written.
  /// `owned_files`: the names this command writes (a previous run's copies of them are replaced
  /// or removed by publish()). Throws InputError on a path that cannot be written or is locked.
  OutputDirectory(std::string path, std::vector<std::string> owned_files);
  /// Removes the temporary folder unless published; releases the lock.
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// The folder the outputs end up in.
  const std::string& path() const { return path_; }
  /// Full path of a file being written (inside the temporary folder until publish()).
  std::string file(const std::string& name) const;
  /// Writes text to file(name); throws RunError when the write fails.
  void writeText(const std::string& name, const std::string& text) const;
  /// For writers that need a path (images, video): the same as file(name).
  std::string temporaryPath(const std::string& name) const { return file(name); }
  /// Kept for writers of the older interface: files are published together by publish().
  void commit(const std::string& /*name*/) const {}
  /// Moves this run's files into path() (summary.json last). Throws RunError on failure.
  void publish();

 private:
  void lock();
  void makeStagingFolder();
  std::string path_;
  std::vector<std::string> owned_files_;
  std::string staging_;
  std::string lock_path_;
  int lock_fd_ = -1;
  bool published_ = false;
};

/// A file written beside other outputs (e.g. --carmen-log): to a unique temporary file in the
/// target's folder, renamed over the target by commit() only when the target is a regular file
/// or absent. The constructor refuses (InputError) a target that is a folder, a device or any
/// other non-regular file, or whose folder cannot be written.
class SideFile {
 public:
  /// `what` names the file in messages (e.g. "--carmen-log").
  SideFile(std::string path, std::string what);
  /// Removes the temporary file unless committed.
  ~SideFile();
  SideFile(const SideFile&) = delete;
  SideFile& operator=(const SideFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::string& path() const { return path_; }
  /// Closes and renames into place; throws RunError when writing or renaming failed.
  void commit();

 private:
  std::string path_, what_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// The files `marblebot run` writes (DESIGN.md), summary.json first.
std::vector<std::string> runOutputFiles();

}  // namespace marblebot
