#pragma once
// A minimal bridge on the far end of a pseudo-terminal, for fuzzing the HMC5883L driver through
// its public entry point (open + read) exactly as it runs on a pty in the simulated lab: it answers
// the driver's commands with the documented replies and, once the stream is switched on, sends the
// fuzz input followed by a sentinel sample line.
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

namespace helmcal::fuzz {

class PtyResponder {
 public:
  explicit PtyResponder(std::string payload) : payload_(std::move(payload)) {
    int slave = -1;
    char name[256] = {};
    if (::openpty(&master_, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    termios raw{};
    ::tcgetattr(master_, &raw);
    ::cfmakeraw(&raw);
    ::tcsetattr(master_, TCSANOW, &raw);
    ::close(slave);  // the driver opens it by name
    slave_path_ = name;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    thread_ = std::thread([this] { loop(); });
  }
  ~PtyResponder() {
    stop_ = true;
    thread_.join();
    ::close(master_);
  }
  PtyResponder(const PtyResponder&) = delete;
  PtyResponder& operator=(const PtyResponder&) = delete;

  const std::string& slave_path() const { return slave_path_; }

 private:
  void loop() {
    std::string in;
    while (!stop_) {
      pollfd p{master_, POLLIN, 0};
      if (!out_.empty()) p.events |= POLLOUT;
      if (::poll(&p, 1, 5) <= 0) continue;
      if (p.revents & POLLIN) {
        char buf[512];
        const ssize_t n = ::read(master_, buf, sizeof buf);
        if (n > 0) in.append(buf, static_cast<std::size_t>(n));
        for (auto eol = in.find('\n'); eol != std::string::npos; eol = in.find('\n')) {
          answer(in.substr(0, eol));
          in.erase(0, eol + 1);
        }
      }
      if ((p.revents & POLLOUT) && !out_.empty()) {
        const ssize_t n = ::write(master_, out_.data(), out_.size());
        if (n > 0) out_.erase(0, static_cast<std::size_t>(n));
      }
    }
  }

  void answer(std::string command) {
    if (!command.empty() && command.back() == '\r') command.pop_back();
    if (command == "ID?") {
      out_ += "#ID fuzz-bridge 1.0\r\n";
      return;
    }
    out_ += "#OK " + command + "\r\n";
    if (command == "STREAM ON" && !sent_payload_) {
      sent_payload_ = true;
      out_ += payload_;
    }
  }

  std::string payload_;
  std::string out_;
  std::string slave_path_;
  int master_ = -1;
  bool sent_payload_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helmcal::fuzz
