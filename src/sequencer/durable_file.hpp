#pragma once
// Append-only files that survive a crash: every append is written and fsync'd before it returns,
// so what the journal says was recorded is on disk. POSIX file descriptors, no buffering.
#include <cstdint>
#include <string>
#include <string_view>

namespace helmcal::sequencer {

class DurableFile {
 public:
  // Opens (creating if needed) for appending. Throws JobError naming the path on failure.
  explicit DurableFile(std::string path);
  ~DurableFile();
  DurableFile(const DurableFile&) = delete;
  DurableFile& operator=(const DurableFile&) = delete;

  // Writes all of `data`, then fdatasync. Returns the file size after the write.
  std::uint64_t append(std::string_view data);
  std::uint64_t size() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Cuts `path` to `size` bytes (resume drops rows the journal never confirmed).
void truncate_file(const std::string& path, std::uint64_t size);

}  // namespace helmcal::sequencer
