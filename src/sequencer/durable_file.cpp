#include "sequencer/durable_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace helmcal::sequencer {

namespace {
JobError io_error(const std::string& path, const char* what) {
  return JobError(path + ": cannot " + what + " (" + std::strerror(errno) + "): check the disk and permissions");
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
}  // namespace

DurableFile::DurableFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error(path_, "open for appending");
}

DurableFile::~DurableFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::uint64_t DurableFile::append(std::string_view data) {
  write_all(fd_, data, path_);
  if (::fdatasync(fd_) != 0) throw io_error(path_, "sync");
  return size();
}

std::uint64_t DurableFile::size() const {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw io_error(path_, "stat");
  return static_cast<std::uint64_t>(st.st_size);
}

void truncate_file(const std::string& path, std::uint64_t size) {
  if (::truncate(path.c_str(), static_cast<off_t>(size)) != 0) throw io_error(path, "truncate");
}

}  // namespace helmcal::sequencer
