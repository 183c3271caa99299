#pragma once
// Files that survive a crash, in one implementation for every module.
//  - write_file_atomically: a reader (a browser on report.html, a tool on calibration.json) sees
//    the old content or the new one, never half of one, and after it returns the new content is
//    on disk, name included (the folder is synced too: a rename lives in the folder).
//  - AppendFile: an append-only file (the journal, measurements.csv) written with plain POSIX
//    descriptors, no buffering; the caller chooses per append whether it must be on disk before
//    the call returns.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace helmcal {

// Writes `content` to a temporary name in the same folder, syncs it, renames it over `path`,
// then syncs the folder. The temporary is removed when any step fails. Throws JobError naming
// the path and the system's reason.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

class AppendFile {
 public:
  // Opens for appending, creating the file (and syncing its folder) if needed. Throws JobError
  // naming the path on failure.
  explicit AppendFile(std::string path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Writes all of `data`, then fdatasync: on disk when it returns. Returns the size after.
  std::uint64_t append_synced(std::string_view data);
  // Writes all of `data` without a sync: it survives the process being killed (it is in the
  // kernel), not a power cut. For data another, synced file can restore. Returns the size after.
  std::uint64_t append_unsynced(std::string_view data);
  // fdatasync of what was appended so far.
  void sync();
  std::uint64_t size() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Cuts `path` to `size_bytes` bytes (resume drops rows the journal never confirmed).
void truncate_file(const std::string& path, std::uint64_t size_bytes);

}  // namespace helmcal
