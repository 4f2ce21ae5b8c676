#include "marblebot/report/output_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "marblebot/core/error.h"

namespace marblebot {
namespace fs = std::filesystem;

namespace {

constexpr const char* kSummary = "summary.json";

// A name no other process or object picks: the pid and 64 random bits. Only the name of a
// temporary file depends on it, never an output (DESIGN.md: same seed, same outputs).
std::string uniqueSuffix() {
  static std::mt19937_64 generator{std::random_device{}()};
  char text[64];
  std::snprintf(text, sizeof text, "%ld-%016llx", static_cast<long>(getpid()),
                static_cast<unsigned long long>(generator()));
  return text;
}

// The folder a path lies in ("." for a bare name).
fs::path parentOf(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

std::string nameOf(const fs::path& path) {
  return path.filename().string();
}

// "out/" names the folder "out": its lock and temporary folder go beside it, not into it.
std::string withoutTrailingSeparator(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  return path;
}

// ".NAME<suffix>", appended piece by piece: GCC 12 gives a false -Wrestrict warning on
// "." + std::string.
std::string hiddenName(const fs::path& path, const std::string& suffix) {
  std::string name = ".";
  name += nameOf(path);
  name += suffix;
  return name;
}

std::string errnoText() {
  return std::strerror(errno);
}

// Creates and removes a file in `folder`: a folder that exists may still refuse writes.
void probeWritable(const fs::path& folder, const std::string& what) {
  const fs::path probe = folder / (".marblebot-probe-" + uniqueSuffix());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0)
    throw InputError(what + ": cannot write into '" + folder.string() + "' (" + errnoText() +
                     "); expected a writable folder");
  ::close(fd);
  ::unlink(probe.c_str());
}

// Renames `from` over `to`, replacing a folder of an earlier run there.
void moveOver(const fs::path& from, const fs::path& to) {
  std::error_code error;
  if (fs::is_directory(fs::symlink_status(to, error))) fs::remove_all(to, error);
  fs::rename(from, to, error);
  if (error)
    throw RunError(to.string() + ": cannot move the new output into place (" + error.message() +
                   ")");
}

}  // namespace

std::vector<std::string> runOutputFiles() {
  return {"summary.json", "trajectory.csv", "marbles.csv", "overview.png",     "groundtruth.tum",
          "estimate.tum", "config.yaml",    "video.mp4",   "localization.json"};
}

OutputDirectory::OutputDirectory(std::string path, std::vector<std::string> owned_files)
    : path_(withoutTrailingSeparator(std::move(path))), owned_files_(std::move(owned_files)) {
  std::error_code error;
  const fs::file_status status = fs::status(path_, error);
  if (fs::exists(status) && !fs::is_directory(status))
    throw InputError(path_ + ": exists and is not a folder; expected an output folder");
  fs::create_directories(parentOf(path_), error);
  if (error || !fs::is_directory(parentOf(path_)))
    throw InputError(path_ + ": cannot create the output folder (" + error.message() + ")");
  lock();
  makeStagingFolder();
  if (fs::is_directory(path_)) probeWritable(path_, path_);
}

void OutputDirectory::lock() {
  lock_path_ = (parentOf(path_) / hiddenName(path_, ".lock")).string();
  // The lock file is removed on release: a second process may have opened the old one just
  // before, so a lock counts only on the file that is still at the path.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw InputError(path_ + ": cannot write beside the output folder (" + errnoText() +
                       "); expected a writable place");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      throw InputError(path_ + ": another marblebot process is writing into this folder (lock " +
                       lock_path_ + "); wait for it or choose another --out");
    }
    struct stat held {
    }, at_path{};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &at_path) == 0 &&
        held.st_ino == at_path.st_ino && held.st_dev == at_path.st_dev) {
      lock_fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw RunError(lock_path_ + ": could not take the lock of the output folder");
}

void OutputDirectory::makeStagingFolder() {
  staging_ = (parentOf(path_) / hiddenName(path_, ".partial-" + uniqueSuffix())).string();
  if (::mkdir(staging_.c_str(), 0755) != 0) {
    const std::string why = errnoText();
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
    throw InputError(path_ + ": cannot write beside the output folder (" + why +
                     "); expected a writable place");
  }
}

OutputDirectory::~OutputDirectory() {
  std::error_code ignored;
  if (!published_) fs::remove_all(staging_, ignored);
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
  }
}

std::string OutputDirectory::file(const std::string& name) const {
  return (fs::path(staging_) / name).string();
}

void OutputDirectory::writeText(const std::string& name, const std::string& text) const {
  const std::string target = file(name);
  std::ofstream out(target, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw RunError(target + ": write failed");
}

void OutputDirectory::publish() {
  MB_ASSERT(!published_, "output folder published twice");
  std::error_code error;
  if (!fs::exists(path_, error)) {
    fs::rename(staging_, path_, error);
    if (error)
      throw RunError(path_ + ": cannot move the outputs into place (" + error.message() + ")");
    published_ = true;
    return;
  }
  // The previous run's marker goes first, so a folder never looks finished while it mixes two
  // runs; then its files that this run does not replace; then this run's files, marker last.
  fs::remove(fs::path(path_) / kSummary, error);
  for (const std::string& name : owned_files_)
    if (!fs::exists(fs::path(staging_) / name)) fs::remove_all(fs::path(path_) / name, error);
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(staging_)) entries.push_back(entry.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& entry : entries)
    if (entry.filename() != kSummary) moveOver(entry, fs::path(path_) / entry.filename());
  if (fs::exists(fs::path(staging_) / kSummary))
    moveOver(fs::path(staging_) / kSummary, fs::path(path_) / kSummary);
  fs::remove(staging_, error);
  published_ = true;
}

SideFile::SideFile(std::string path, std::string what)
    : path_(std::move(path)), what_(std::move(what)) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path_, error);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw InputError(what_ + " " + path_ +
                     ": exists and is not a regular file (a folder, device, link or pipe); "
                     "expected a new or regular file");
  const fs::path folder = parentOf(path_);
  if (!fs::is_directory(folder, error))
    throw InputError(what_ + " " + path_ + ": the folder '" + folder.string() + "' does not exist");
  temporary_ = (folder / hiddenName(path_, ".partial-" + uniqueSuffix())).string();
  const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(what_ + " " + path_ + ": cannot write into '" + folder.string() + "' (" +
                     errnoText() + ")");
  ::close(fd);
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(what_ + " " + path_ + ": cannot be written");
}

SideFile::~SideFile() {
  if (committed_) return;
  out_.close();
  ::unlink(temporary_.c_str());
}

void SideFile::commit() {
  out_.close();
  if (!out_) throw RunError(what_ + " " + path_ + ": writing failed (disk full?)");
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path_, error);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw RunError(what_ + " " + path_ + ": is no longer a regular file; not replaced");
  fs::rename(temporary_, path_, error);
  if (error)
    throw RunError(what_ + " " + path_ + ": cannot move into place (" + error.message() + ")");
  committed_ = true;
}

}  // namespace marblebot
