#include "common/durable_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace helmcal {

namespace fs = std::filesystem;

namespace {

JobError io_error(const std::string& path, std::string_view what) {
  return JobError(fmt::format("{}: cannot {} ({}): check that the folder exists, is writable and the disk is not full",
                              path, what, std::strerror(errno)));
}

void write_all(int fd, std::string_view data, const std::string& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw io_error(path, "write");
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

// A rename or a new name is an entry in the folder: without this sync a power cut may undo it
// even though the file's own data are on disk.
void sync_folder(const fs::path& file) {
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw io_error(folder.string(), "open the folder to sync it");
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (rc != 0) throw io_error(folder.string(), "sync the folder");
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) {
  // The pid keeps two writers (the sequencer and `helmcal report`) off each other's temp file.
  const fs::path temp = path.parent_path() / fmt::format(".{}.tmp-{}", path.filename().string(), ::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw io_error(path.string(), fmt::format("create {}", temp.filename().string()));
  auto fail = [&](std::string_view what) {
    const int saved = errno;
    std::error_code ignored;
    fs::remove(temp, ignored);
    errno = saved;
    return io_error(path.string(), what);
  };
  try {
    write_all(fd, content, path.string());
  } catch (const JobError&) {
    ::close(fd);
    throw fail("write");
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    throw fail("sync");
  }
  if (::close(fd) != 0) throw fail("close");
  if (std::rename(temp.c_str(), path.c_str()) != 0) throw fail("rename the temporary file");
  sync_folder(path);
}

AppendFile::AppendFile(std::string path) : path_(std::move(path)) {
  const bool existed = fs::exists(path_);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error(path_, "open for appending");
  if (!existed) {
    try {
      sync_folder(path_);
    } catch (...) {
      ::close(fd_);
      throw;
    }
  }
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::uint64_t AppendFile::append_synced(std::string_view data) {
  write_all(fd_, data, path_);
  sync();
  return size();
}

std::uint64_t AppendFile::append_unsynced(std::string_view data) {
  write_all(fd_, data, path_);
  return size();
}

void AppendFile::sync() {
  if (::fdatasync(fd_) != 0) throw io_error(path_, "sync");
}

std::uint64_t AppendFile::size() const {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw io_error(path_, "stat");
  return static_cast<std::uint64_t>(st.st_size);
}

void truncate_file(const std::string& path, std::uint64_t size_bytes) {
  if (::truncate(path.c_str(), static_cast<off_t>(size_bytes)) != 0) throw io_error(path, "truncate");
}

}  // namespace helmcal
