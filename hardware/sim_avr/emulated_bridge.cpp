#include "hardware/sim_avr/emulated_bridge.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

extern "C" {
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_irq.h>
}

#include "hardware/sim_avr/qmc5883l_stub.hpp"
#include "hardware/sim_avr/twi_slave.hpp"

namespace helmcal::sim_avr {
namespace {

constexpr std::uint32_t kAvrHz = 16'000'000;  // Uno and Nano crystal
constexpr unsigned kBaud = 115200;            // the sketch's Serial.begin
// A UART byte is 10 bits (8N1): the host's bytes reach the AVR no faster than that.
constexpr avr_cycle_count_t kCyclesPerByte = kAvrHz / (kBaud / 10);
constexpr avr_cycle_count_t kSliceCycles = kAvrHz / 2000;  // 0.5 ms between host-side chores

}  // namespace

std::string built_firmware_elf() {
#ifdef HELMCAL_FIRMWARE_ELF
  return HELMCAL_FIRMWARE_ELF;
#else
  return "";
#endif
}

struct EmulatedBridge::Impl {
  explicit Impl(EmulatedBridgeConfig c) : config(std::move(c)) {
    elf_firmware_t firmware{};
    if (!std::filesystem::exists(config.elf_path) ||
        elf_read_firmware(config.elf_path.c_str(), &firmware) != 0) {
      throw std::runtime_error(fmt::format("cannot read firmware '{}': build it with scripts/firmware.sh",
                                           config.elf_path));
    }
    avr = avr_make_mcu_by_name("atmega328p");
    if (avr == nullptr) throw std::runtime_error("simavr has no atmega328p");
    avr_init(avr);
    avr->frequency = kAvrHz;
    avr_load_firmware(avr, &firmware);
    release(firmware);
    avr->log = 0;  // simavr's own chatter (e.g. a NACKed address) is not the test's output
    open_pty();
    connect_uart();
    connect_bus();
  }

  ~Impl() {
    stop();
    slaves.clear();
    avr_terminate(avr);
    if (!config.link_path.empty()) std::filesystem::remove(config.link_path);
    ::close(master);
    ::close(slave);
  }

  // avr_load_firmware copied the image into the AVR: what elf_read_firmware allocated goes.
  static void release(elf_firmware_t& f) {
    std::free(f.flash);
    std::free(f.eeprom);
    std::free(f.fuse);
    std::free(f.lockbits);
    for (std::uint32_t i = 0; i < f.symbolcount; ++i) std::free(f.symbol[i]);
    std::free(f.symbol);
  }

  void open_pty() {
    char name[128] = {};
    termios raw{};
    ::cfmakeraw(&raw);
    if (::openpty(&master, &slave, name, &raw, nullptr) != 0) throw std::runtime_error("openpty failed");
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
    pty_path = name;
    if (!config.link_path.empty()) {
      std::filesystem::remove(config.link_path);
      std::filesystem::create_symlink(pty_path, config.link_path);
    }
  }

  // UART 0: what the AVR sends goes to the pty; the host's bytes are fed at the baud rate while
  // the AVR's receive FIFO has room (XON).
  void connect_uart() {
    std::uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~AVR_UART_FLAG_STDIO;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_uart_byte, this);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), on_xon, this);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), on_xoff, this);
  }

  static void on_uart_byte(avr_irq_t*, std::uint32_t value, void* param) {
    auto* self = static_cast<Impl*>(param);
    const char byte = static_cast<char>(value & 0xFF);
    // Nobody reading yet: the bytes wait in the pty's buffer (or are lost, as on a real port).
    [[maybe_unused]] const ssize_t n = ::write(self->master, &byte, 1);
  }
  static void on_xon(avr_irq_t*, std::uint32_t, void* param) { static_cast<Impl*>(param)->xon = true; }
  static void on_xoff(avr_irq_t*, std::uint32_t, void* param) { static_cast<Impl*>(param)->xon = false; }

  double now_s() const { return static_cast<double>(avr->cycle) / kAvrHz; }

  void connect_bus() {
    if (config.chip == BusChip::hmc5883l) {
      hmc = std::make_unique<sim::Hmc5883lChip>(config.hmc, [this](double) { return config.field_gauss(); });
      TwiDevice d;
      d.address = sim::kHmcI2cAddress;
      d.start = [this](bool reading) {
        if (!reading) hmc->i2c_start();
      };
      d.write = [this](std::uint8_t b) { hmc->i2c_write(b); };
      d.read = [this] { return hmc->i2c_read(); };
      d.stop = [this] { hmc->i2c_stop(); };
      slaves.push_back(std::make_unique<TwiSlave>(avr, std::move(d), [this] { hmc->advance_to(now_s()); }));
    } else if (config.chip == BusChip::qmc5883l) {
      qmc = std::make_unique<Qmc5883lStub>();
      TwiDevice d;
      d.address = kQmcI2cAddress;
      d.start = [this](bool reading) { qmc->start(reading); };
      d.write = [this](std::uint8_t b) { qmc->write(b); };
      d.read = [this] { return qmc->read(); };
      slaves.push_back(std::make_unique<TwiSlave>(avr, std::move(d), nullptr));
    }
  }

  void pump_host_input() {
    char buffer[64];
    const ssize_t n = ::read(master, buffer, sizeof buffer);
    for (ssize_t i = 0; i < n; ++i) host_bytes.push_back(static_cast<std::uint8_t>(buffer[i]));
    if (!host_bytes.empty() && xon && avr->cycle >= next_feed_cycle) {
      avr_raise_irq(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), host_bytes.front());
      host_bytes.pop_front();
      next_feed_cycle = avr->cycle + kCyclesPerByte;
    }
  }

  void run() {
    const auto wall_start = std::chrono::steady_clock::now();
    const double avr_start_s = now_s();
    while (running) {
      const avr_cycle_count_t slice_end = avr->cycle + (host_bytes.empty() ? kSliceCycles : kCyclesPerByte);
      while (avr->cycle < slice_end) {
        const int state = avr_run(avr);
        if (state == cpu_Done || state == cpu_Crashed) {
          running = false;
          break;
        }
      }
      if (hmc) hmc->advance_to(now_s());
      pump_host_input();
      // Paced to real time, so the driver's timeouts mean what they say (and a fast host does
      // not spin a core for nothing). A slower host simply runs the AVR slower.
      const double ahead_s = (now_s() - avr_start_s) -
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      if (ahead_s > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead_s));
      seconds = now_s();
    }
  }

  void start() {
    if (thread.joinable()) return;
    running = true;
    thread = std::thread([this] { run(); });
  }
  void stop() {
    running = false;
    if (thread.joinable()) thread.join();
  }

  EmulatedBridgeConfig config;
  avr_t* avr = nullptr;
  int master = -1;
  int slave = -1;
  std::string pty_path;
  std::unique_ptr<sim::Hmc5883lChip> hmc;
  std::unique_ptr<Qmc5883lStub> qmc;
  std::vector<std::unique_ptr<TwiSlave>> slaves;
  std::deque<std::uint8_t> host_bytes;
  avr_cycle_count_t next_feed_cycle = 0;
  bool xon = true;
  std::atomic<bool> running{false};
  std::atomic<double> seconds{0};
  std::thread thread;
};

EmulatedBridge::EmulatedBridge(EmulatedBridgeConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
EmulatedBridge::~EmulatedBridge() = default;
void EmulatedBridge::start() { impl_->start(); }
void EmulatedBridge::stop() { impl_->stop(); }
std::string EmulatedBridge::path() const {
  return impl_->config.link_path.empty() ? impl_->pty_path : impl_->config.link_path;
}
double EmulatedBridge::avr_seconds() const { return impl_->seconds; }

}  // namespace helmcal::sim_avr
