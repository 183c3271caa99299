#pragma once
// A client of `helmcal hil` for the tests: a TCP connection sending and reading the protocol's
// lines (docs/hil.md), as another program on the network would, and the server's address and token
// read from what `helmcal hil` prints.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>

namespace helmcal::reliability {

struct HilEndpoint {
  std::string host;
  int port = 0;
  std::string token;
};

// "listening on 127.0.0.1:40123 (token 0f...)" in the output of `helmcal hil`.
inline std::optional<HilEndpoint> hil_endpoint_in(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex(R"(listening on ([0-9.]+):(\d+) \(token ([0-9a-f]+)\))"))) return std::nullopt;
  return HilEndpoint{m[1], std::stoi(m[2]), m[3]};
}

class HilLineClient {
 public:
  explicit HilLineClient(const HilEndpoint& at) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(at.port));
    ::inet_pton(AF_INET, at.host.c_str(), &addr.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) close();
  }
  ~HilLineClient() { close(); }
  HilLineClient(const HilLineClient&) = delete;
  HilLineClient& operator=(const HilLineClient&) = delete;

  bool connected() const { return fd_ >= 0; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  void send_line(const std::string& line) {
    const std::string text = line + "\n";
    if (fd_ >= 0) (void)::send(fd_, text.data(), text.size(), MSG_NOSIGNAL);
  }
  void send(const nlohmann::json& j) { send_line(j.dump()); }

  // The next line, or nullopt at the end of the stream or after `timeout`; `closed` tells which.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const auto newline = buffer_.find('\n');
      if (newline != std::string::npos) {
        std::string line = buffer_.substr(0, newline);
        buffer_.erase(0, newline + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (fd_ < 0 || left.count() <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) {
        closed_ = true;
        close();
        return std::nullopt;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  // The next reply of `type` (samples and other pushed lines before it are passed over).
  std::optional<nlohmann::json> reply_of(const std::string& type, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto line = read_line(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!line) return std::nullopt;
      const auto j = nlohmann::json::parse(*line, nullptr, false);
      if (!j.is_discarded() && j.value("type", "") == type) return j;
    }
    return std::nullopt;
  }
  bool closed_by_server() const { return closed_; }

 private:
  int fd_ = -1;
  std::string buffer_;
  bool closed_ = false;
};

}  // namespace helmcal::reliability
