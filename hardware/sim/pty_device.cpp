#include "hardware/sim/pty_device.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <filesystem>
#include <thread>
#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <boost/asio.hpp>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/line_assembler.hpp"

namespace helmcal::sim {

namespace asio = boost::asio;
using SteadyClock = std::chrono::steady_clock;

struct PtyDevice::Impl {
  Impl(std::string n, std::uint64_t seed, std::string link) : name(std::move(n)), link_path(std::move(link)), rng(seed) {}

  std::string name;
  std::string link_path;
  std::mt19937_64 rng;  // io thread only

  asio::io_context io;
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work;
  asio::posix::stream_descriptor master{io};
  asio::steady_timer tick_timer{io};
  asio::steady_timer retry_timer{io};
  int slave_fd = -1;
  std::thread thread;
  std::array<char, 256> read_buffer{};
  hardware::LineAssembler assembler;
  LineHandler on_line;
  TickHandler on_tick;
  TickObserver observe_tick;
  SteadyClock::time_point next_tick;
  bool plugged = false;  // io thread only

  mutable std::mutex mutex;  // guards the fields below, shared with other threads
  std::string slave_path;
  std::chrono::nanoseconds period{std::chrono::milliseconds(100)};
  SerialFaults faults;
  bool running = false;

  bool is_running() const {
    std::lock_guard lock(mutex);
    return running;
  }

  SerialFaults current_faults() const {
    std::lock_guard lock(mutex);
    return faults;
  }

  void open_pty() {
    int m = -1;
    int s = -1;
    std::array<char, 128> name_buffer{};
    termios raw{};
    ::cfmakeraw(&raw);
    // Raw from the start: no echo of what the simulator writes, no CR/LF translation.
    if (::openpty(&m, &s, name_buffer.data(), &raw, nullptr) != 0) {
      throw hardware::HardwareError("simulated " + name + ": openpty failed (" + std::strerror(errno) +
                                    "): check /dev/ptmx and /dev/pts are available");
    }
    ::fcntl(m, F_SETFL, ::fcntl(m, F_GETFL) | O_NONBLOCK);
    ::fcntl(m, F_SETFD, FD_CLOEXEC);
    ::fcntl(s, F_SETFD, FD_CLOEXEC);
    master.assign(m);
    // Holding the slave open keeps the master readable when no driver is attached.
    slave_fd = s;
    {
      std::lock_guard lock(mutex);
      slave_path = name_buffer.data();
    }
    assembler.clear();
    plugged = true;
    update_link(name_buffer.data());
  }

  void close_pty() {
    boost::system::error_code ignored;
    master.cancel(ignored);
    master.close(ignored);
    if (slave_fd >= 0) ::close(slave_fd);
    slave_fd = -1;
    plugged = false;
    // Unplugged means gone: a dangling link could name a pseudo-terminal the kernel gives to
    // someone else next.
    if (!link_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(link_path, ec);
    }
  }

  void update_link(const std::string& target) {
    if (link_path.empty()) return;
    // Replace atomically, so a driver never sees the link missing while the device is plugged.
    const std::string tmp = link_path + ".tmp";
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    std::filesystem::create_symlink(target, tmp, ec);
    if (!ec) std::filesystem::rename(tmp, link_path, ec);
  }

  void start_read() {
    if (!plugged) return;
    master.async_read_some(asio::buffer(read_buffer), [this](const boost::system::error_code& ec, std::size_t n) {
      if (ec == asio::error::operation_aborted || !plugged) return;
      if (ec) {
        // EIO while no one holds the slave, for instance: try again shortly, do not spin.
        retry_timer.expires_after(std::chrono::milliseconds(20));
        retry_timer.async_wait([this](const boost::system::error_code& e) {
          if (!e && is_running()) start_read();
        });
        return;
      }
      assembler.feed(std::string_view(read_buffer.data(), n));
      const SerialFaults f = current_faults();
      while (auto line = assembler.next_line()) {
        // A stalled or unplugged device hears nothing.
        if (!f.stalled && !f.unplugged && on_line) on_line(*line);
      }
      start_read();
    });
  }

  void apply_plug_state() {
    if (!is_running()) return;  // a change posted just before stop() runs in its final poll
    const SerialFaults f = current_faults();
    if (f.unplugged && plugged) {
      close_pty();
    } else if (!f.unplugged && !plugged) {
      try {
        open_pty();
        start_read();
      } catch (const hardware::HardwareError&) {
        // Stays unplugged; the next fault change or tick tries again.
      }
    }
  }

  void schedule_tick() {
    std::chrono::nanoseconds p;
    {
      std::lock_guard lock(mutex);
      p = period;
    }
    next_tick += p;
    const auto now = SteadyClock::now();
    if (next_tick < now - p * 4) next_tick = now;  // fell far behind: do not burst to catch up
    tick_timer.expires_at(next_tick);
    tick_timer.async_wait([this](const boost::system::error_code& ec) {
      // A tick that had already expired when stop() cancelled the timer still runs, with no
      // error, from stop()'s final poll: it must not plug the device in again (it would make the
      // link anew after stop() removed it).
      if (ec || !is_running()) return;
      if (observe_tick) observe_tick(next_tick, SteadyClock::now());
      apply_plug_state();
      const SerialFaults f = current_faults();
      if (plugged && !f.stalled && on_tick) on_tick();
      schedule_tick();
    });
  }

  void write_raw(std::string_view bytes) {
    if (!plugged) return;
    const int fd = master.native_handle();
    while (!bytes.empty()) {
      const ssize_t n = ::write(fd, bytes.data(), bytes.size());
      if (n <= 0) return;  // buffer full (no one reading) or closed: a real device's bytes are lost too
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
  }

  void send_line(std::string_view line) {
    const SerialFaults f = current_faults();
    if (f.stalled || f.unplugged || !plugged) return;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (f.garbage_probability > 0 && u(rng) < f.garbage_probability) {
      static constexpr char kNoise[] = "~!@$%^&()_=?;:|xq\x7f\x01\x1b";
      std::uniform_int_distribution<int> len(3, 30);
      std::uniform_int_distribution<std::size_t> pick(0, sizeof kNoise - 2);
      std::string noise;
      const int n = len(rng);
      for (int i = 0; i < n; ++i) noise.push_back(kNoise[pick(rng)]);
      noise += "\r\n";
      write_raw(noise);
    }
    if (f.partial_probability > 0 && u(rng) < f.partial_probability && line.size() > 1) {
      // Cut short with no terminator: the rest is lost and the next line runs into it.
      std::uniform_int_distribution<std::size_t> cut(1, line.size() - 1);
      write_raw(line.substr(0, cut(rng)));
      return;
    }
    std::string full(line);
    full += "\r\n";
    write_raw(full);
  }
};

PtyDevice::PtyDevice(std::string name, std::uint64_t seed, std::string link_path)
    : impl_(std::make_unique<Impl>(std::move(name), seed, std::move(link_path))) {}

PtyDevice::~PtyDevice() { stop(); }

void PtyDevice::start(LineHandler on_line, TickHandler on_tick, std::chrono::nanoseconds tick_period) {
  if (running()) return;
  Impl& d = *impl_;
  d.on_line = std::move(on_line);
  d.on_tick = std::move(on_tick);
  {
    std::lock_guard lock(d.mutex);
    d.period = tick_period;
    d.running = true;
  }
  d.io.restart();
  d.work.emplace(d.io.get_executor());
  if (!d.current_faults().unplugged) {
    d.open_pty();
    d.start_read();
  }
  d.next_tick = SteadyClock::now();
  d.schedule_tick();
  d.thread = std::thread([&d] { d.io.run(); });
}

void PtyDevice::stop() {
  Impl& d = *impl_;
  {
    std::lock_guard lock(d.mutex);
    if (!d.running) return;
    d.running = false;
  }
  d.work.reset();
  d.io.stop();
  if (d.thread.joinable()) d.thread.join();
  boost::system::error_code ignored;
  d.tick_timer.cancel(ignored);
  d.retry_timer.cancel(ignored);
  // Let the cancelled handlers run out now, so a later start() does not find them queued; then
  // unplug, so that nothing they did can leave the pty or its link behind.
  d.io.restart();
  d.io.poll();
  d.close_pty();
}

bool PtyDevice::running() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->running;
}

std::string PtyDevice::path() const {
  if (!impl_->link_path.empty()) return impl_->link_path;
  return slave_path();
}

std::string PtyDevice::slave_path() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->slave_path;
}

void PtyDevice::set_tick_period(std::chrono::nanoseconds period) {
  std::lock_guard lock(impl_->mutex);
  impl_->period = period;
}

void PtyDevice::observe_ticks(TickObserver observer) { impl_->observe_tick = std::move(observer); }

void PtyDevice::set_faults(const SerialFaults& faults) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->faults = faults;
  }
  // Plugging happens on the device's thread, where the descriptor lives.
  if (running()) asio::post(impl_->io, [d = impl_.get()] { d->apply_plug_state(); });
}

SerialFaults PtyDevice::faults() const { return impl_->current_faults(); }

void PtyDevice::send_line(std::string_view line) { impl_->send_line(line); }

}  // namespace helmcal::sim
