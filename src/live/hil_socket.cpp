#include "live/hil_socket.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "common/error.hpp"

namespace helmcal::live {

HilConnection::HilConnection(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {
  // Each reply is one small line: sent at once, not held back for more (Nagle).
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  // A client that stops reading blocks a send for a second at most (then it is dropped).
  const timeval limit{1, 0};
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
}

HilConnection::~HilConnection() { close(); }

void HilConnection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::vector<std::string> HilConnection::read_lines(std::chrono::milliseconds timeout, std::size_t max_line_bytes) {
  std::vector<std::string> lines;
  if (fd_ < 0) return lines;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return lines;
  char buffer[8192];
  const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
  if (n <= 0) {
    if (n == 0 || (errno != EINTR && errno != EAGAIN)) close();
    return lines;
  }
  for (ssize_t i = 0; i < n; ++i) {
    const char c = buffer[i];
    if (c == '\n') {
      if (!skipping_) lines.push_back(std::move(pending_));
      pending_.clear();
      skipping_ = false;
      continue;
    }
    if (skipping_) continue;
    pending_.push_back(c);
    if (pending_.size() > max_line_bytes) {
      lines.push_back(std::move(pending_));  // one byte over: the parser names it too long
      pending_.clear();
      skipping_ = true;
    }
  }
  return lines;
}

bool HilConnection::send(const std::string& text) {
  std::size_t sent = 0;
  while (fd_ >= 0 && sent < text.size()) {
    const ssize_t n = ::send(fd_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      close();
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  return fd_ >= 0;
}

HilListener::HilListener(const LiveAddress& address, const std::string& option_text) : host_(address.host) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICHOST | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(address.port);
  if (::getaddrinfo(address.host.c_str(), port.c_str(), &hints, &found) != 0 || found == nullptr) {
    throw InputError(fmt::format("{}: '{}' is not an address of this machine: give one, e.g. 127.0.0.1:0",
                                 option_text, address.host));
  }
  const std::unique_ptr<addrinfo, void (*)(addrinfo*)> owned(found, ::freeaddrinfo);
  fd_ = ::socket(found->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (fd_ < 0 || ::bind(fd_, found->ai_addr, found->ai_addrlen) != 0 || ::listen(fd_, 1) != 0) {
    const std::string why = std::strerror(errno);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw InputError(fmt::format("{}: cannot listen there ({}): give a free port, or port 0 for any free one",
                                 option_text, why));
  }
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length);
  port_ = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                            : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
}

HilListener::~HilListener() {
  if (fd_ >= 0) ::close(fd_);
}

std::string HilListener::address() const {
  return host_.find(':') != std::string::npos ? fmt::format("[{}]:{}", host_, port_) : fmt::format("{}:{}", host_, port_);
}

std::optional<std::unique_ptr<HilConnection>> HilListener::accept(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
  sockaddr_storage peer{};
  socklen_t length = sizeof peer;
  const int fd = ::accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &length, SOCK_CLOEXEC);
  if (fd < 0) return std::nullopt;
  char host[NI_MAXHOST] = "?";
  char service[NI_MAXSERV] = "?";
  ::getnameinfo(reinterpret_cast<sockaddr*>(&peer), length, host, sizeof host, service, sizeof service,
                NI_NUMERICHOST | NI_NUMERICSERV);
  return std::make_unique<HilConnection>(fd, fmt::format("{}:{}", host, service));
}

}  // namespace helmcal::live
