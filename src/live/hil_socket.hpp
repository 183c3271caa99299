#pragma once
// The sockets of `helmcal hil` (docs/hil.md): a TCP listener for one client at a time and the
// client's connection, read as lines. Plain POSIX sockets polled with timeouts, on the serving
// thread: the server waits for a line, a sample to push or a client's silence, never for more
// than a few milliseconds at a time.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "live/live_address.hpp"

namespace helmcal::live {

class HilConnection {
 public:
  explicit HilConnection(int fd, std::string peer);
  ~HilConnection();
  HilConnection(const HilConnection&) = delete;
  HilConnection& operator=(const HilConnection&) = delete;

  const std::string& peer() const { return peer_; }
  bool open() const { return fd_ >= 0; }

  // Waits up to `timeout` for data and returns the complete lines received (without their '\n').
  // A line longer than `max_line_bytes` is returned cut to that length plus one byte, so the
  // parser refuses it, and the rest of it is skipped. Sets open() false when the client closed.
  std::vector<std::string> read_lines(std::chrono::milliseconds timeout, std::size_t max_line_bytes);
  // Sends the whole text; false (and open() false) when the client is gone or stops reading for a second.
  bool send(const std::string& text);
  void close();

 private:
  int fd_ = -1;
  std::string peer_;
  std::string pending_;
  bool skipping_ = false;  // inside an over-long line, up to its newline
};

class HilListener {
 public:
  // Binds and listens; InputError (exit 2) when the address cannot be bound (in use, not local).
  HilListener(const LiveAddress& address, const std::string& option_text);
  ~HilListener();
  HilListener(const HilListener&) = delete;
  HilListener& operator=(const HilListener&) = delete;

  // "127.0.0.1:40123": the port bound (a free one for port 0).
  std::string address() const;
  // The next client, or nullopt when none connected within `timeout`.
  std::optional<std::unique_ptr<HilConnection>> accept(std::chrono::milliseconds timeout);

 private:
  int fd_ = -1;
  std::string host_;
  unsigned short port_ = 0;
};

}  // namespace helmcal::live
