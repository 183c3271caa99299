#include "hardware/lab_lock.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

namespace helmcal::hardware {

namespace fs = std::filesystem;

namespace {

LockEndpoint serial_endpoint(const std::string& path) {
  LockEndpoint e;
  // A serial device server ("tcp://host:port") is a TCP endpoint without units.
  if (path.rfind("tcp://", 0) == 0) {
    const std::string rest = path.substr(6);
    const auto colon = rest.rfind(':');
    e.kind = LockEndpoint::Kind::tcp;
    e.host = rest.substr(0, colon);
    e.port = colon == std::string::npos ? 0 : std::atoi(rest.c_str() + colon + 1);
    return e;
  }
  e.kind = LockEndpoint::Kind::serial;
  e.device = path;
  return e;
}

// A file name from a key: everything but [A-Za-z0-9.-] becomes '_'.
std::string file_name_of(const std::string& key) {
  std::string name = key;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  }
  return name + ".lock";
}

void write_holder(int fd, const LockHolder& me) {
  const std::string text = fmt::format("pid={}\ncommand={}\nrun_folder={}\n", me.pid, me.command, me.run_folder);
  if (::ftruncate(fd, 0) != 0) return;
  (void)!::pwrite(fd, text.data(), text.size(), 0);
}

// One name per host: "localhost" and "127.0.0.1" are one supply, so they must give one lock. The
// host is resolved (the first IPv4 address, else the first IPv6 one, as numeric text); a name that
// does not resolve is kept as written (the driver will say it cannot connect).
std::string resolved_host(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || found == nullptr) return host;
  std::string v4, v6;
  for (const addrinfo* a = found; a != nullptr; a = a->ai_next) {
    char text[INET6_ADDRSTRLEN] = {};
    if (a->ai_family == AF_INET && v4.empty()) {
      ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a->ai_addr)->sin_addr, text, sizeof text);
      v4 = text;
    } else if (a->ai_family == AF_INET6 && v6.empty()) {
      ::inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(a->ai_addr)->sin6_addr, text, sizeof text);
      v6 = text;
    }
  }
  ::freeaddrinfo(found);
  return !v4.empty() ? v4 : !v6.empty() ? v6 : host;
}

bool process_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

std::string LockEndpoint::key() const {
  if (kind == Kind::tcp) {
    return unit >= 0 ? fmt::format("tcp:{}:{}:{}", host, port, unit) : fmt::format("tcp:{}:{}", host, port);
  }
  // Two names of one device (/dev/serial/by-id/... and /dev/ttyUSB0) must give one lock.
  std::error_code ec;
  const fs::path real = fs::canonical(device, ec);
  return "serial:" + (ec ? device : real.string());
}

std::vector<LockEndpoint> lab_endpoints(const LabConfig& config) {
  std::vector<LockEndpoint> out;
  // Every link the supply's map uses (supply.link and supply.links): a serial link is one device,
  // a TCP link one lock per unit behind it (a gateway may serve other units to another lab).
  for (const auto& link : supply_links(config.supply)) {
    if (link.config.kind == ModbusLinkConfig::Kind::rtu) {
      out.push_back(serial_endpoint(link.config.rtu.device));
      continue;
    }
    for (int unit : link.unit_ids) {
      LockEndpoint e;
      e.kind = LockEndpoint::Kind::tcp;
      e.host = link.config.tcp.host;
      e.port = link.config.tcp.port;
      e.unit = unit;
      out.push_back(e);
    }
  }
  for (const LabSensor& sensor : config.sensors) out.push_back(serial_endpoint(sensor.serial().path));
  out.push_back(serial_endpoint(config.reference.serial.path));
  if (config.monitor && !config.monitor->is_reference) out.push_back(serial_endpoint(config.monitor->line.serial.path));
  return out;
}

std::string LockHolder::describe() const {
  std::string d = fmt::format("pid {} (helmcal {}", pid, command.empty() ? "?" : command);
  if (!run_folder.empty()) d += ", run folder " + run_folder;
  d += ")";
  return d;
}

std::string lock_runtime_dir() {
  if (const char* env = std::getenv("HELMCAL_RUNTIME_DIR"); env && *env) return env;
  std::error_code ec;
  return fs::is_directory("/run/lock", ec) ? "/run/lock/helmcal" : "/tmp/helmcal-lock";
}

LockHolder read_lock_holder(const std::string& lock_file) {
  LockHolder h;
  std::ifstream in(lock_file);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq);
    const std::string v = line.substr(eq + 1);
    if (k == "pid") h.pid = std::atol(v.c_str());
    if (k == "command") h.command = v;
    if (k == "run_folder") h.run_folder = v;
  }
  return h;
}

LabLock::LabLock(std::vector<LockEndpoint> endpoints, const LockHolder& me, const std::string& runtime_dir) {
  std::error_code ec;
  if (!fs::is_directory(runtime_dir, ec)) {
    fs::create_directories(runtime_dir, ec);
    // Every user's helmcal must see every other's locks: world-writable and sticky, as /tmp.
    ::chmod(runtime_dir.c_str(), 01777);
  }
  for (auto& e : endpoints) {
    if (e.kind == LockEndpoint::Kind::tcp) e.host = resolved_host(e.host);
  }
  std::sort(endpoints.begin(), endpoints.end(),
            [](const LockEndpoint& a, const LockEndpoint& b) { return a.key() < b.key(); });
  std::set<std::string> taken;
  try {
    for (const auto& e : endpoints) {
      const std::string key = e.key();
      if (!taken.insert(key).second) continue;
      const std::string file = (fs::path(runtime_dir) / file_name_of(key)).string();
      // A holder that ends cleanly removes its lock file while it still holds the lock: a file
      // locked here that is no longer the one at `file` was removed under us, so open it anew.
      int fd = -1;
      for (int attempt = 0; attempt < 100; ++attempt) {
        fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd < 0) break;
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) break;  // held: reported below
        struct stat locked {}, named {};
        if (::fstat(fd, &locked) == 0 && ::stat(file.c_str(), &named) == 0 && locked.st_ino == named.st_ino &&
            locked.st_dev == named.st_dev) {
          break;
        }
        ::close(fd);
        fd = -1;
      }
      if (fd < 0) {
        throw HardwareError(fmt::format("lab lock: cannot open {} ({}): check that {} is writable, or set "
                                        "HELMCAL_RUNTIME_DIR to a folder that is",
                                        file, std::strerror(errno), runtime_dir));
      }
      ::fchmod(fd, 0666);  // whatever the umask: the next user must be able to lock it too
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd);
        const LockHolder h = read_lock_holder(file);
        const std::string state =
            process_alive(h.pid) ? "" : " (that process has ended: its guardian is still making the coils safe)";
        throw LabBusy(fmt::format("the lab is in use: {} is held by {}{}; wait for it to finish, or stop it, "
                                  "then run again",
                                  key, h.describe(), state));
      }
      fds_.push_back(fd);
      files_.push_back(file);
      write_holder(fd, me);
      keys_.push_back(key);
      if (e.kind == LockEndpoint::Kind::serial) {
        // The node itself, for programs that lock the device the usual way. A device that is not
        // there (unplugged) has nothing to lock yet: the driver will say so when it opens it.
        const int dev = ::open(e.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
        if (dev >= 0) {
          if (::flock(dev, LOCK_EX | LOCK_NB) != 0) {
            ::close(dev);
            throw LabBusy(fmt::format("the lab is in use: serial device {} is locked by another program; close "
                                      "it (`fuser -v {}` names it), then run again",
                                      e.device, e.device));
          }
          fds_.push_back(dev);
          files_.emplace_back();
        }
      }
    }
  } catch (...) {
    release();
    throw;
  }
}

LabLock::~LabLock() { release(); }

LabLock::LabLock(LabLock&& other) noexcept
    : fds_(std::move(other.fds_)), files_(std::move(other.files_)), keys_(std::move(other.keys_)) {
  other.fds_.clear();
  other.files_.clear();
}

LabLock& LabLock::operator=(LabLock&& other) noexcept {
  if (this != &other) {
    release();
    fds_ = std::move(other.fds_);
    files_ = std::move(other.files_);
    keys_ = std::move(other.keys_);
    other.fds_.clear();
    other.files_.clear();
  }
  return *this;
}

void LabLock::release() noexcept {
  // Remove each lock file while still holding its lock (a waiting acquirer then sees it is gone),
  // then close: closing the last descriptor of each releases its flock. Every entry here is a lock
  // this process holds; the caller makes sure no guardian shares them any more.
  for (std::size_t i = 0; i < fds_.size(); ++i) {
    if (!files_[i].empty()) ::unlink(files_[i].c_str());
    ::close(fds_[i]);
  }
  fds_.clear();
  files_.clear();
  keys_.clear();
}

}  // namespace helmcal::hardware
