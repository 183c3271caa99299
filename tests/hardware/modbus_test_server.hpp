#pragma once
// A plain libmodbus TCP server on loopback for driver tests: a bank of registers and coils per
// unit id, a record of every request, and a hook that lets a test play the device (e.g. make the
// readback follow the setpoint). Not the simulated supply: this one knows no physics.
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace helmcal::testing {

class ModbusTestServer {
 public:
  struct Request {
    int unit;
    int function;
    int address;
    std::vector<std::uint16_t> values;  // written values (coils: 0/1), empty for reads
    long sequence = 0;  // order of arrival across every server of the process (several links)
  };
  using Hook = std::function<void(int unit, modbus_mapping_t& bank)>;

  explicit ModbusTestServer(std::set<int> units, int size = 128) {
    for (int u : units) banks_[u] = modbus_mapping_new(size, size, size, size);
    ctx_ = modbus_new_tcp("127.0.0.1", 0);
    listen_fd_ = modbus_tcp_listen(ctx_, 4);
    if (listen_fd_ < 0) throw std::runtime_error("test server cannot listen");
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] { loop(); });
  }

  ~ModbusTestServer() {
    stop_ = true;
    thread_.join();
    for (int fd : clients_) ::close(fd);
    ::close(listen_fd_);
    modbus_free(ctx_);
    for (auto& [u, m] : banks_) modbus_mapping_free(m);
  }

  int port() const { return port_; }

  void on_write(Hook hook) {
    std::lock_guard lock(mutex_);
    hook_ = std::move(hook);
  }

  std::vector<Request> requests() const {
    std::lock_guard lock(mutex_);
    return requests_;
  }
  void clear_requests() {
    std::lock_guard lock(mutex_);
    requests_.clear();
  }

  std::uint16_t holding(int unit, int address) const {
    std::lock_guard lock(mutex_);
    return banks_.at(unit)->tab_registers[address];
  }
  void set_holding(int unit, int address, std::uint16_t v) {
    std::lock_guard lock(mutex_);
    banks_.at(unit)->tab_registers[address] = v;
  }
  void set_input(int unit, int address, std::uint16_t v) {
    std::lock_guard lock(mutex_);
    banks_.at(unit)->tab_input_registers[address] = v;
  }
  // Silent: requests are read and never answered, as from a unit unplugged behind its adapter.
  void set_silent(bool silent) { silent_ = silent; }

  void set_coil(int unit, int address, bool on) {
    std::lock_guard lock(mutex_);
    banks_.at(unit)->tab_bits[address] = on ? 1 : 0;
  }
  bool coil(int unit, int address) const {
    std::lock_guard lock(mutex_);
    return banks_.at(unit)->tab_bits[address] != 0;
  }

 private:
  static std::atomic<long>& sequence_counter() {
    static std::atomic<long> counter{0};
    return counter;
  }
  static std::uint16_t word(const std::uint8_t* q, int i) { return static_cast<std::uint16_t>((q[i] << 8) | q[i + 1]); }

  void serve(int fd, bool& keep) {
    std::uint8_t q[MODBUS_TCP_MAX_ADU_LENGTH];
    modbus_set_socket(ctx_, fd);
    const int rc = modbus_receive(ctx_, q);
    if (rc < 0) {
      keep = false;
      return;
    }
    if (rc == 0 || silent_) return;
    const int h = modbus_get_header_length(ctx_);
    Request r{q[h - 1], q[h], word(q, h + 1), {}};
    if (r.function == MODBUS_FC_WRITE_SINGLE_REGISTER) r.values = {word(q, h + 3)};
    if (r.function == MODBUS_FC_WRITE_SINGLE_COIL) r.values = {static_cast<std::uint16_t>(q[h + 3] ? 1 : 0)};
    if (r.function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
      for (int i = 0; i < word(q, h + 3); ++i) r.values.push_back(word(q, h + 6 + 2 * i));
    }
    r.sequence = ++sequence_counter();
    std::lock_guard lock(mutex_);
    requests_.push_back(r);
    auto it = banks_.find(r.unit);
    if (it == banks_.end()) {
      modbus_reply_exception(ctx_, q, MODBUS_EXCEPTION_GATEWAY_TARGET);
      return;
    }
    modbus_reply(ctx_, q, rc, it->second);
    if (!r.values.empty() && hook_) hook_(r.unit, *it->second);
  }

  void loop() {
    while (!stop_) {
      fd_set set;
      FD_ZERO(&set);
      FD_SET(listen_fd_, &set);
      int max_fd = listen_fd_;
      for (int fd : clients_) {
        FD_SET(fd, &set);
        max_fd = std::max(max_fd, fd);
      }
      timeval tv{0, 20000};
      if (select(max_fd + 1, &set, nullptr, nullptr, &tv) <= 0) continue;
      if (FD_ISSET(listen_fd_, &set)) {
        const int fd = ::accept(listen_fd_, nullptr, nullptr);
        if (fd >= 0) clients_.push_back(fd);
      }
      for (std::size_t i = 0; i < clients_.size();) {
        bool keep = true;
        if (FD_ISSET(clients_[i], &set)) serve(clients_[i], keep);
        if (!keep) {
          ::close(clients_[i]);
          clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
          ++i;
        }
      }
    }
  }

  std::map<int, modbus_mapping_t*> banks_;
  modbus_t* ctx_ = nullptr;
  int listen_fd_ = -1;
  int port_ = 0;
  std::vector<int> clients_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> silent_{false};
  mutable std::mutex mutex_;
  std::vector<Request> requests_;
  Hook hook_;
};

}  // namespace helmcal::testing
