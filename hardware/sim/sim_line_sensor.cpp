#include "hardware/sim/sim_line_sensor.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "common/yaml_reader.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/sim/line_commands.hpp"
#include "hardware/sim/pty_device.hpp"
#include "hardware/sim/sim_element.hpp"
#include "hardware/sim/sim_serial_yaml.hpp"

namespace helmcal::sim {

double rm3100_gain_lsb_per_ut(int cycle_count) {
  switch (cycle_count) {
    case 50: return 20.0;
    case 100: return 38.0;
    case 200: return 75.0;
    default: return 0.0;
  }
}

SimLineSensorConfig parse_sim_line_sensor_config(const YAML::Node& node, const std::string& file,
                                                 const std::string& section) {
  SimLineSensorConfig c;
  if (!node || node.IsNull()) return c;
  const yaml::Section f(file, node, section,
                        {"type", "truth", "mounting_rotation_deg", "position_m", "truth_field_ut", "noise_ut",
                         "rate_hz", "cycle_count", "seed", "checksum", "streaming", "link_path", "faults"});
  read_truth(f, c.truth);
  read_mounting(f, c.mounting);
  if (auto p = f.triple("position_m")) c.position_m = Vec3((*p)[0], (*p)[1], (*p)[2]);
  f.read("truth_field_ut", c.truth_field_ut);
  if (!(c.truth_field_ut > 0)) f.fail("truth_field_ut", "must be positive (the paper's 60 uT)");
  f.read("noise_ut", c.noise_ut);
  if (!(c.noise_ut >= 0)) f.fail("noise_ut", "must not be negative");
  f.read("rate_hz", c.rate_hz);
  if (!(c.rate_hz > 0 && c.rate_hz <= 1000)) f.fail("rate_hz", "must be in 0..1000 Hz");
  f.read("cycle_count", c.cycle_count);
  if (rm3100_gain_lsb_per_ut(c.cycle_count) <= 0) f.fail("cycle_count", "must be 50, 100 or 200 (the RM3100's gain table)");
  f.read("seed", c.seed);
  f.read("checksum", c.checksum);
  f.read("streaming", c.streaming);
  f.read("link_path", c.link_path);
  c.faults = parse_serial_faults(f.get("faults"), file, section + ".faults");
  return c;
}

struct SimLineSensorDevice::Impl {
  Impl(World& w, SimLineSensorConfig c)
      : world(w), config(std::move(c)), pty("line sensor", config.seed, config.link_path), rng(config.seed + 1) {
    streaming = config.streaming;
    pty.set_faults(config.faults);
  }

  World& world;
  const SimLineSensorConfig config;
  PtyDevice pty;
  std::mt19937_64 rng;  // device thread only
  bool streaming;

  void send_sample() {
    Vec3 b = sensed_field_ut(world, config.truth, config.mounting, config.position_m, config.truth_field_ut);
    if (config.noise_ut > 0) {
      std::normal_distribution<double> noise(0.0, config.noise_ut);
      b += Vec3(noise(rng), noise(rng), noise(rng));
    }
    // The RM3100 reports whole counts; the microcontroller scales them back to nT.
    const double gain = rm3100_gain_lsb_per_ut(config.cycle_count);
    const Vec3 nt = (b * gain).array().round().matrix() * (1000.0 / gain);
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "M,%.1f,%.1f,%.1f", nt.x(), nt.y(), nt.z());
    pty.send_line(config.checksum ? hardware::with_checksum(buffer) : std::string(buffer));
  }

  void on_line(const std::string& line) {
    answer_line_command(pty, line, {"RM3100-LINE 1.0 SIM CC=" + std::to_string(config.cycle_count), [this] { send_sample(); }, &streaming});
  }

  void on_tick() {
    if (streaming) send_sample();
  }
};

SimLineSensorDevice::SimLineSensorDevice(World& world, SimLineSensorConfig config)
    : impl_(std::make_unique<Impl>(world, std::move(config))) {}

SimLineSensorDevice::~SimLineSensorDevice() { stop(); }

void SimLineSensorDevice::start() {
  Impl* d = impl_.get();
  d->pty.start([d](const std::string& line) { d->on_line(line); }, [d] { d->on_tick(); },
               tick_period_of(d->config.rate_hz));
}

void SimLineSensorDevice::stop() { impl_->pty.stop(); }
std::string SimLineSensorDevice::path() const { return impl_->pty.path(); }
void SimLineSensorDevice::set_faults(const SerialFaults& f) { impl_->pty.set_faults(f); }
SerialFaults SimLineSensorDevice::faults() const { return impl_->pty.faults(); }
const SimLineSensorConfig& SimLineSensorDevice::config() const { return impl_->config; }

}  // namespace helmcal::sim
