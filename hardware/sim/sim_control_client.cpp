#include "hardware/sim/sim_control_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/tcp_endpoint.hpp"

namespace helmcal::sim {

using hardware::HardwareError;
using hardware::Orientation;
using hardware::parse_orientation;
using hardware::Vec3;
using hardware::parse_tcp_endpoint;

namespace {

using SteadyClock = std::chrono::steady_clock;

int remaining_ms(SteadyClock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now()).count();
  return left > 0 ? static_cast<int>(left) : 0;
}

// "key=value" pairs of a reply, in order.
std::string field_of(const std::string& reply, const std::string& key) {
  std::istringstream in(reply);
  std::string token;
  while (in >> token) {
    if (token.rfind(key + "=", 0) == 0) return token.substr(key.size() + 1);
  }
  return {};
}

Vec3 parse_vec(const std::string& text, const std::string& what) {
  Vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v(0) >> c1 >> v(1) >> c2 >> v(2)) || c1 != ',' || c2 != ',') {
    throw HardwareError("simulation control: reply has no readable " + what + " ('" + text + "')");
  }
  return v;
}

std::string exact_number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

}  // namespace

SimControlClient::SimControlClient(std::string endpoint, std::chrono::milliseconds timeout)
    : endpoint_(std::move(endpoint)), timeout_(timeout) {
  std::tie(host_, port_) = parse_tcp_endpoint(endpoint_);
}

SimControlClient::~SimControlClient() {
  std::lock_guard lock(mutex_);
  disconnect_locked();
}

void SimControlClient::disconnect_locked() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pending_.clear();
}

void SimControlClient::connect_locked() {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host_.c_str(), std::to_string(port_).c_str(), &hints, &found) != 0 || !found) {
    throw HardwareError("simulation control " + endpoint_ + ": cannot resolve '" + host_ + "'");
  }
  std::string last_error = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc < 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, static_cast<int>(timeout_.count()));
      int err = rc == 1 ? 0 : ETIMEDOUT;
      socklen_t len = sizeof err;
      if (rc == 1) ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      rc = err == 0 ? 0 : -1;
      errno = err;
    }
    if (rc == 0) {
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      fd_ = fd;
      break;
    }
    last_error = std::strerror(errno);
    ::close(fd);
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) {
    throw HardwareError("simulation control " + endpoint_ + ": cannot connect (" + last_error +
                        "); is `helmcal simulate` running, and is this its endpoint?");
  }
}

std::string SimControlClient::exchange_locked(const std::string& line) {
  const auto deadline = SteadyClock::now() + timeout_;
  const std::string request = line + "\n";
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd_, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, remaining_ms(deadline)) <= 0) throw std::runtime_error("send timed out");
      continue;
    }
    throw std::runtime_error(std::string("send failed: ") + std::strerror(errno));
  }
  for (;;) {
    const auto eol = pending_.find('\n');
    if (eol != std::string::npos) {
      std::string reply = pending_.substr(0, eol);
      pending_.erase(0, eol + 1);
      if (!reply.empty() && reply.back() == '\r') reply.pop_back();
      return reply;
    }
    pollfd p{fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, remaining_ms(deadline));
    if (rc <= 0) throw std::runtime_error("no reply within " + std::to_string(timeout_.count()) + " ms");
    char buf[1024];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n == 0) throw std::runtime_error("the simulator closed the connection");
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw std::runtime_error(std::string("receive failed: ") + std::strerror(errno));
    }
    pending_.append(buf, static_cast<std::size_t>(n));
  }
}

std::string SimControlClient::command(const std::string& line) {
  std::lock_guard lock(mutex_);
  std::string reply;
  // One retry on a fresh connection: the simulator may have been restarted, or the old
  // connection timed out.
  for (int attempt = 0;; ++attempt) {
    try {
      if (fd_ < 0) connect_locked();
      reply = exchange_locked(line);
      break;
    } catch (const HardwareError&) {
      disconnect_locked();
      throw;
    } catch (const std::exception& e) {
      disconnect_locked();
      if (attempt >= 1) {
        throw HardwareError("simulation control " + endpoint_ + ": '" + line + "': " + e.what() +
                            "; check that `helmcal simulate` is still running");
      }
    }
  }
  if (reply == "ok") return {};
  if (reply.rfind("ok ", 0) == 0) return reply.substr(3);
  const std::string reason = reply.rfind("error ", 0) == 0 ? reply.substr(6) : reply;
  throw HardwareError("simulation control " + endpoint_ + " refused '" + line + "': " + reason);
}

void SimControlClient::set_orientation(Orientation o) { command("orient " + std::string(to_string(o))); }

Orientation SimControlClient::orientation() {
  const std::string reply = command("orientation?");
  const auto o = parse_orientation(reply);
  if (!o) throw HardwareError("simulation control " + endpoint_ + ": unknown orientation '" + reply + "'");
  return *o;
}

void SimControlClient::set_reference_position(const Vec3& p) {
  command("reference_at " + exact_number(p(0)) + "," + exact_number(p(1)) + "," + exact_number(p(2)));
}

Vec3 SimControlClient::reference_position_m() {
  return parse_vec(field_of(command("reference_at?"), "reference_at_m"), "reference_at_m");
}

SimSupplyState SimControlClient::supply_state() {
  const std::string reply = command("supply?");
  SimSupplyState s;
  s.outputs_on = field_of(reply, "outputs") == "on";
  s.setpoint_a = parse_vec(field_of(reply, "setpoint_a"), "setpoint_a");
  s.output_a = parse_vec(field_of(reply, "output_a"), "output_a");
  try {
    s.status_bits = static_cast<std::uint16_t>(std::stoul(field_of(reply, "status_bits")));
  } catch (const std::exception&) {
    throw HardwareError("simulation control: reply has no readable status_bits ('" + reply + "')");
  }
  return s;
}

SimRelayState SimControlClient::relay_state() {
  const std::string reply = command("relays?");
  SimRelayState r;
  r.present = field_of(reply, "relays") == "on";
  if (!r.present) return r;
  const std::string bits = field_of(reply, "reversed");
  try {
    if (bits.size() != 3) throw std::invalid_argument("reversed");
    for (std::size_t i = 0; i < 3; ++i) r.reversed[i] = bits[i] == '1';
    r.switches = std::stoi(field_of(reply, "switches"));
    r.under_current = std::stoi(field_of(reply, "under_current"));
  } catch (const std::exception&) {
    throw HardwareError("simulation control: unreadable relay state ('" + reply + "')");
  }
  return r;
}

std::pair<Vec3, Vec3> SimControlClient::field_ut() {
  const std::string reply = command("field?");
  return {parse_vec(field_of(reply, "centre_ut"), "centre_ut"), parse_vec(field_of(reply, "sensor_ut"), "sensor_ut")};
}

std::pair<double, Vec3> SimControlClient::ambient() {
  const std::string reply = command("ambient?");
  return {std::stod(field_of(reply, "t_s")), parse_vec(field_of(reply, "ambient_ut"), "ambient_ut")};
}

Vec3 SimControlClient::field_at_sensor_ut(const std::string& name) {
  return parse_vec(field_of(command("field? " + name), "fixture_ut"), "fixture_ut");
}

void SimControlClient::set_modbus_faults(const SimModbusFaults& f) {
  command("fault modbus drop=" + exact_number(f.drop_probability) + " late=" + exact_number(f.late_probability) +
          " late_ms=" + std::to_string(f.late_ms) + " exception=" + exact_number(f.exception_probability));
}

void SimControlClient::close_modbus_connections() { command("fault modbus close"); }

void SimControlClient::trip_supply(int fault_bit) { command("fault supply trip=" + std::to_string(fault_bit)); }

void SimControlClient::set_sensor_faults(const std::string& name, const SimSerialFaults& f) {
  set_serial_faults("sensor:" + name, f);
}

void SimControlClient::set_serial_faults(const std::string& device, const SimSerialFaults& f) {
  std::string line = "fault " + device;
  if (f.garbage_probability) line += " garbage=" + exact_number(*f.garbage_probability);
  if (f.partial_probability) line += " partial=" + exact_number(*f.partial_probability);
  if (f.stalled) line += std::string(" stall=") + (*f.stalled ? "on" : "off");
  if (f.unplugged) line += *f.unplugged ? " unplug" : " replug";
  if (f.overflow) line += std::string(" overflow=") + (*f.overflow ? "on" : "off");
  command(line);
}

void SimControlClient::clear_faults() { command("fault clear"); }

}  // namespace helmcal::sim
