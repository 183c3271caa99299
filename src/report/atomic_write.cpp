#include "report/atomic_write.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/error.hpp"

namespace helmcal::report {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  // The pid keeps two writers (the sequencer and `helmcal report`) off each other's temp file.
  const std::filesystem::path temp =
      path.parent_path() / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    return JobError("cannot write " + path.string() + ": " + what + " (" + reason +
                    "); check that the folder exists, is writable and the disk is not full");
  };
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) throw fail("cannot create " + temp.filename().string());
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  if (std::fclose(f) != 0 || !written || !flushed) throw fail("write failed");
  if (std::rename(temp.c_str(), path.c_str()) != 0) throw fail("rename failed");
}

}  // namespace helmcal::report
