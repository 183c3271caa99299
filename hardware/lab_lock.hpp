#pragma once
// One campaign per lab: while a command drives a lab it holds an exclusive lock on every link
// endpoint of it. Linux lets two processes open one tty or talk to one Modbus unit at once, and
// two helmcal commands would then split each other's samples and fight over the setpoints.
//
// For every endpoint a lock file in the runtime folder (lock_runtime_dir()) is flock'ed and holds
// who has it (pid, command, run folder). A serial device node is flock'ed as well, so that any
// program that locks the node the usual way also sees it taken; the serial drivers add TIOCEXCL
// on the line they open (hardware/serial/exclusive_tty.hpp). flock locks die with the last
// descriptor of their open file, so the lock of a dead process is free again at once, unless its
// guardian (which inherits the descriptors, src/session/guardian_client.cpp) still makes the coils safe.
#include <string>
#include <vector>

#include "hardware/hardware_error.hpp"
#include "hardware/lab_config.hpp"

namespace helmcal::hardware {

// A serial device (path, "/dev/ttyUSB0"), or a TCP endpoint (host, port, Modbus unit; unit -1 for
// a serial device server that has no units).
struct LockEndpoint {
  enum class Kind { serial, tcp };
  Kind kind = Kind::serial;
  std::string device;  // serial: the path as configured
  std::string host;    // tcp
  int port = 0;
  int unit = -1;
  // "serial:/dev/pts/3" (symlinks resolved) or "tcp:127.0.0.1:1502:1": the order locks are taken
  // in, and the lock file's name. LabLock resolves a TCP host first ("localhost" locks as
  // 127.0.0.1), so two names of one host give one lock.
  std::string key() const;
};

// Every endpoint of the lab's links: the supply (RTU device, or host:port:unit for each unit id of
// its channels), the sensor and the reference. Several links simply mean several locks.
std::vector<LockEndpoint> lab_endpoints(const LabConfig& config);

// Who holds a lab: written into each lock file by the holder.
struct LockHolder {
  long pid = 0;
  std::string command;     // "run", "field", "check", "read", "guard"
  std::string run_folder;  // empty outside a campaign
  std::string describe() const;  // "pid 4711 (helmcal run, run folder runs/x)"
};

// Another command holds the lab. Exit code 1 (JobError).
class LabBusy : public HardwareError {
 public:
  using HardwareError::HardwareError;
};

// $HELMCAL_RUNTIME_DIR if set, else /run/lock/helmcal (shared by every user of the machine, as
// the locks must be), else /tmp/helmcal-lock. Created with mode 1777.
std::string lock_runtime_dir();

class LabLock {
 public:
  // Takes every endpoint's lock, in the order of their keys, without waiting. Throws LabBusy
  // naming the endpoint and its holder (and releases what it had taken) when one is held.
  LabLock(std::vector<LockEndpoint> endpoints, const LockHolder& me, const std::string& runtime_dir);
  LabLock() = default;
  ~LabLock();
  LabLock(LabLock&& other) noexcept;
  LabLock& operator=(LabLock&& other) noexcept;
  LabLock(const LabLock&) = delete;
  LabLock& operator=(const LabLock&) = delete;

  // The open descriptors that carry the locks: a guardian inherits them (clear FD_CLOEXEC in the
  // child), so the lab stays locked until it has made the coils safe.
  const std::vector<int>& descriptors() const { return fds_; }
  const std::vector<std::string>& keys() const { return keys_; }

 private:
  void release() noexcept;
  std::vector<int> fds_;
  std::vector<std::string> files_;  // the lock file of each descriptor; empty for a device node
  std::vector<std::string> keys_;
};

// The holder recorded in a lock file, if it can be read.
LockHolder read_lock_holder(const std::string& lock_file);

}  // namespace helmcal::hardware
