// Lets libserialport 0.1.1 open a pseudo-terminal, for helmcal-flush-soak only (never linked into
// helmcal). sp_get_port_by_name() wants /sys/class/tty/<name> (a pty slave has none) and sp_open()
// wants the modem-line ioctls TIOCMGET/TIOCMBIS/TIOCMBIC (a pty answers ENOTTY). This file answers
// those two questions for ptys, as the program's own definitions of lstat, readlink and ioctl that
// the dynamic linker gives libserialport before libc's. Everything the soak measures — sp_flush,
// sp_blocking_read_next, sp_nonblocking_read, i.e. tcflush, poll and read — runs unchanged.
#include <dlfcn.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <algorithm>
#include <cstring>

namespace {

constexpr char kPtsSysfsPrefix[] = "/sys/class/tty/pts/";
// A target without "usb" or "bluetooth" in it: libserialport then calls the port a native one.
constexpr char kNativeTarget[] = "../../devices/virtual/tty/pts";

bool is_pts_sysfs(const char* path) {
  return path != nullptr && std::strncmp(path, kPtsSysfsPrefix, sizeof kPtsSysfsPrefix - 1) == 0;
}

template <class F>
F real(const char* name) {
  return reinterpret_cast<F>(::dlsym(RTLD_NEXT, name));
}

}  // namespace

extern "C" {

// glibc 2.36's libserialport imports lstat as __lxstat.
int __lxstat(int version, const char* path, struct stat* buf) {
  static const auto next = real<int (*)(int, const char*, struct stat*)>("__lxstat");
  if (is_pts_sysfs(path)) {
    std::memset(buf, 0, sizeof *buf);
    buf->st_mode = S_IFLNK | 0777;
    return 0;
  }
  return next(version, path, buf);
}

ssize_t readlink(const char* path, char* out, size_t size) noexcept {
  static const auto next = real<ssize_t (*)(const char*, char*, size_t)>("readlink");
  if (is_pts_sysfs(path)) {
    const size_t n = std::min(size, sizeof kNativeTarget - 1);
    std::memcpy(out, kNativeTarget, n);
    return static_cast<ssize_t>(n);
  }
  return next(path, out, size);
}

int ioctl(int fd, unsigned long request, ...) noexcept {
  static const auto next = real<int (*)(int, unsigned long, ...)>("ioctl");
  va_list args;
  va_start(args, request);
  void* arg = va_arg(args, void*);
  va_end(args);
  const int r = next(fd, request, arg);
  const bool modem_lines = request == TIOCMGET || request == TIOCMBIS || request == TIOCMBIC || request == TIOCMSET;
  if (r < 0 && modem_lines && (errno == ENOTTY || errno == EINVAL)) {
    if (request == TIOCMGET) *static_cast<int*>(arg) = 0;  // no modem lines asserted
    return 0;
  }
  return r;
}

}  // extern "C"
