#include "hardware/sim/sim_monitor.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "common/yaml_reader.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/sim/line_commands.hpp"
#include "hardware/sim/pty_device.hpp"
#include "hardware/sim/sim_serial_yaml.hpp"

namespace helmcal::sim {

SimMonitorConfig parse_sim_monitor_config(const YAML::Node& node, const std::string& file) {
  SimMonitorConfig c;
  if (!node || node.IsNull()) return c;
  const yaml::Section f(file, node, "simulation.monitor",
                        {"position_m", "offset_ut", "scale_error", "orthogonality_deg", "range_ut", "noise_ut",
                         "rate_hz", "seed", "streaming", "link_path", "faults"});
  if (auto p = f.triple("position_m")) c.position_m = Vec3((*p)[0], (*p)[1], (*p)[2]);
  f.read_vec3("offset_ut", c.offset_ut);
  f.read_vec3("scale_error", c.scale_error);
  if (c.scale_error.cwiseAbs().maxCoeff() >= 0.5) f.fail("scale_error", "must be a fraction of 1 (0.005 is 0.5 %)");
  f.read_vec3("orthogonality_deg", c.orthogonality_deg);
  if (c.orthogonality_deg.cwiseAbs().maxCoeff() >= 10) f.fail("orthogonality_deg", "must be a few tenths of a degree");
  if (auto v = f.positive("range_ut")) c.range_ut = *v;
  if (auto v = f.number_in("noise_ut", 0.0, 10.0)) c.noise_ut = *v;
  f.read("rate_hz", c.rate_hz);
  if (!(c.rate_hz > 0 && c.rate_hz <= 1000)) f.fail("rate_hz", "must be in 0..1000 Hz");
  f.read("seed", c.seed);
  f.read("streaming", c.streaming);
  f.read("link_path", c.link_path);
  c.faults = parse_serial_faults(f.get("faults"), file, "simulation.monitor.faults");
  return c;
}

Mat3 monitor_response(const SimMonitorConfig& config) {
  const Vec3 a = config.orthogonality_deg * (std::numbers::pi / 180.0);
  // x is the reference axis; y leans towards x, z towards x and y (lower triangular).
  Mat3 t = Mat3::Identity();
  t(1, 0) = std::sin(a.x());
  t(2, 0) = std::sin(a.y());
  t(2, 1) = std::sin(a.z());
  return (Vec3::Ones() + config.scale_error).asDiagonal() * t;
}

Vec3 monitor_reading_ut(const World& world, const SimMonitorConfig& config) {
  const Vec3 b = monitor_response(config) * world.field_at_cage_point_ut(config.position_m.value_or(Vec3::Zero())) +
                 config.offset_ut;
  return b.cwiseMax(-config.range_ut).cwiseMin(config.range_ut);
}

struct SimMonitorDevice::Impl {
  Impl(World& w, SimMonitorConfig c)
      : world(w), config(std::move(c)), pty("monitor", config.seed, config.link_path), rng(config.seed + 1) {
    streaming = config.streaming;
    pty.set_faults(config.faults);
  }

  World& world;
  const SimMonitorConfig config;
  PtyDevice pty;
  std::mt19937_64 rng;  // device thread only
  bool streaming;

  void send_sample() {
    Vec3 b = monitor_reading_ut(world, config);
    if (config.noise_ut > 0) {
      std::normal_distribution<double> noise(0.0, config.noise_ut);
      b += Vec3(noise(rng), noise(rng), noise(rng));
    }
    const Vec3 nt = b * 1000.0;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "F,%.1f,%.1f,%.1f", nt.x(), nt.y(), nt.z());
    pty.send_line(hardware::with_checksum(buffer));
  }

  void on_line(const std::string& line) {
    answer_line_command(pty, line, {"FLUXGATE-MONITOR-SIM helmcal 1.0", [this] { send_sample(); }, &streaming});
  }

  void on_tick() {
    if (streaming) send_sample();
  }
};

SimMonitorDevice::SimMonitorDevice(World& world, SimMonitorConfig config)
    : impl_(std::make_unique<Impl>(world, std::move(config))) {}

SimMonitorDevice::~SimMonitorDevice() { stop(); }

void SimMonitorDevice::start() {
  Impl* d = impl_.get();
  d->pty.start([d](const std::string& line) { d->on_line(line); }, [d] { d->on_tick(); },
               tick_period_of(d->config.rate_hz));
}

void SimMonitorDevice::stop() { impl_->pty.stop(); }
std::string SimMonitorDevice::path() const { return impl_->pty.path(); }
void SimMonitorDevice::set_faults(const SerialFaults& f) { impl_->pty.set_faults(f); }
SerialFaults SimMonitorDevice::faults() const { return impl_->pty.faults(); }
const SimMonitorConfig& SimMonitorDevice::config() const { return impl_->config; }

}  // namespace helmcal::sim
