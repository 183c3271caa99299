#include "hardware/sim/sim_reference.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "hardware/serial/line_checksum.hpp"
#include "hardware/sim/line_commands.hpp"
#include "hardware/sim/pty_device.hpp"
#include "hardware/sim/sim_serial_yaml.hpp"

namespace helmcal::sim {
namespace {

using namespace std::chrono;


}  // namespace

SimReferenceConfig parse_sim_reference_config(const YAML::Node& node, const std::string& file) {
  SimReferenceConfig c;
  if (!node || node.IsNull()) return c;
  const yaml::Section f(file, node, "simulation.reference");
  f.allow_only({"offset_ut", "noise_ut", "rate_hz", "seed", "streaming", "link_path", "faults"});
  f.read_vec3("offset_ut", c.offset_ut);
  f.read("noise_ut", c.noise_ut);
  if (!(c.noise_ut >= 0)) f.fail("noise_ut", "must not be negative");
  f.read("rate_hz", c.rate_hz);
  if (!(c.rate_hz > 0 && c.rate_hz <= 1000)) f.fail("rate_hz", "must be in 0..1000 Hz");
  f.read("seed", c.seed);
  f.read("streaming", c.streaming);
  f.read("link_path", c.link_path);
  c.faults = parse_serial_faults(f.get("faults"), file, "simulation.reference.faults");
  return c;
}

struct SimReferenceDevice::Impl {
  Impl(World& w, SimReferenceConfig c)
      : world(w), config(std::move(c)), pty("reference", config.seed, config.link_path), rng(config.seed + 1) {
    streaming = config.streaming;
    pty.set_faults(config.faults);
  }

  World& world;
  const SimReferenceConfig config;
  PtyDevice pty;
  std::mt19937_64 rng;  // device thread only
  bool streaming;

  void send_sample() {
    std::normal_distribution<double> noise(0.0, config.noise_ut);
    Vec3 b = world.field_at_reference_ut() + config.offset_ut;
    if (config.noise_ut > 0) b += Vec3(noise(rng), noise(rng), noise(rng));
    const Vec3 nt = b * 1000.0;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "R,%.1f,%.1f,%.1f", nt.x(), nt.y(), nt.z());
    pty.send_line(hardware::with_checksum(buffer));
  }

  void on_line(const std::string& line) {
    answer_line_command(pty, line, {"VEMA-SIM helmcal 1.0", [this] { send_sample(); }, &streaming});
  }

  void on_tick() {
    if (streaming) send_sample();
  }
};

SimReferenceDevice::SimReferenceDevice(World& world, SimReferenceConfig config)
    : impl_(std::make_unique<Impl>(world, std::move(config))) {}

SimReferenceDevice::~SimReferenceDevice() { stop(); }

void SimReferenceDevice::start() {
  Impl* d = impl_.get();
  d->pty.start([d](const std::string& line) { d->on_line(line); }, [d] { d->on_tick(); }, tick_period_of(d->config.rate_hz));
}

void SimReferenceDevice::stop() { impl_->pty.stop(); }
std::string SimReferenceDevice::path() const { return impl_->pty.path(); }
void SimReferenceDevice::set_faults(const SerialFaults& f) { impl_->pty.set_faults(f); }
SerialFaults SimReferenceDevice::faults() const { return impl_->pty.faults(); }
const SimReferenceConfig& SimReferenceDevice::config() const { return impl_->config; }

}  // namespace helmcal::sim
