#include "hardware/sim/sim_sensor.hpp"

#include <atomic>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "calibration/inverse_model.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/serial/magnetometer_config.hpp"
#include "hardware/sim/hmc5883l_chip.hpp"
#include "hardware/sim/pty_device.hpp"
#include "hardware/sim/sim_element.hpp"
#include "hardware/sim/sim_serial_yaml.hpp"

namespace helmcal::sim {
namespace {

using namespace std::chrono;
using hardware::kHmcOverflow;
using hardware::kUtPerGauss;

constexpr double kMaxSimRateHz = 1000.0;


std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) {
    for (char& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    out.push_back(t);
  }
  return out;
}

}  // namespace

SimSensorConfig parse_sim_sensor_config(const YAML::Node& node, const std::string& file, const std::string& section) {
  SimSensorConfig c;
  if (!node || node.IsNull()) return c;
  const yaml::Section f(file, node, section);
  f.allow_only({"type", "truth", "mounting_rotation_deg", "position_m", "truth_field_ut", "noise_ut", "rate_hz", "gain_lsb_per_gauss", "seed", "axis_order",
                "axis_signs", "self_test_bias_gauss", "checksum", "link_path", "faults"});
  read_truth(f, c.truth);
  read_mounting(f, c.mounting);
  if (auto p = f.triple("position_m")) c.position_m = Vec3((*p)[0], (*p)[1], (*p)[2]);
  f.read("truth_field_ut", c.truth_field_ut);
  if (!(c.truth_field_ut > 0)) f.fail("truth_field_ut", "must be positive (the paper's 60 uT)");
  f.read("noise_ut", c.noise_ut);
  if (!(c.noise_ut >= 0)) f.fail("noise_ut", "must not be negative");
  f.read("rate_hz", c.rate_hz);
  if (!(c.rate_hz > 0 && c.rate_hz <= kMaxSimRateHz)) f.fail("rate_hz", "must be in 0..1000 Hz");
  f.read("gain_lsb_per_gauss", c.gain_lsb_per_gauss);
  if (hardware::hmc_gain_index(c.gain_lsb_per_gauss) < 0) {
    f.fail("gain_lsb_per_gauss", "must be one of 1370 1090 820 660 440 390 330 230");
  }
  f.read("seed", c.seed);
  if (f.has("axis_order") || f.has("axis_signs")) {
    const hardware::AxisMap m = hardware::parse_axis_map(node, file);
    if (f.has("axis_order")) c.emit_order = m.order;
    if (f.has("axis_signs")) c.emit_sign = m.sign;
  }
  f.read_vec3("self_test_bias_gauss", c.self_test_bias_gauss);
  f.read("checksum", c.checksum);
  f.read("link_path", c.link_path);
  c.faults = parse_serial_faults(f.get("faults"), file, section + ".faults");
  return c;
}

struct SimSensorDevice::Impl {
  Impl(World& w, SimSensorConfig c)
      : world(w),
        config(std::move(c)),
        pty("sensor", config.seed, config.link_path),
        rng(config.seed + 1),
        chip(chip_config(config), [this](double) { return element_field_gauss(); }) {
    rate_hz = config.rate_hz;
    pty.set_faults(config.faults);
    // The sketch's start-up: continuous mode at the configured gain (hmc5883l_bridge.ino setup()).
    write_register(kRegConfigB, static_cast<std::uint8_t>(hardware::hmc_gain_index(config.gain_lsb_per_gauss) << 5));
    write_register(kRegMode, 0x00);
  }

  static Hmc5883lChipConfig chip_config(const SimSensorConfig& c) {
    Hmc5883lChipConfig chip;
    for (std::size_t a = 0; a < 3; ++a) chip.bias_gauss[a] = c.self_test_bias_gauss[static_cast<Eigen::Index>(a)];
    chip.dead_axis = c.dead_axis;
    return chip;
  }

  World& world;
  const SimSensorConfig config;
  PtyDevice pty;
  // State of the simulated bridge: touched only on the device thread.
  std::mt19937_64 rng;
  Hmc5883lChip chip;
  double rate_hz;
  bool streaming = true;
  // As the sketch: the measurement under way at a change was (partly) taken with the old
  // settings, and the chip keeps the old gain for one more (datasheet p.13): drop two.
  int discard_samples = 1;

  void reply(const std::string& text) { pty.send_line(text); }

  // The field at the chip's element, in gauss, chip axes X, Y, Z: the distorted truth plus noise.
  std::array<double, 3> element_field_gauss() {
    const Vec3 raw_ut = sensed_field_ut(world, config.truth, config.mounting, config.position_m, config.truth_field_ut);
    std::normal_distribution<double> noise(0.0, config.noise_ut);
    std::array<double, 3> out{};
    for (int a = 0; a < 3; ++a) {
      out[static_cast<std::size_t>(a)] = (raw_ut[a] + (config.noise_ut > 0 ? noise(rng) : 0.0)) / kUtPerGauss;
    }
    return out;
  }

  void write_register(std::uint8_t reg, std::uint8_t value) {
    chip.i2c_start();
    chip.i2c_write(reg);
    chip.i2c_write(value);
    chip.i2c_stop();
    discard_samples = 2;
  }
  std::uint8_t config_a() const { return chip.peek(kRegConfigA); }
  void set_config_a(std::uint8_t mask, std::uint8_t bits) {
    write_register(kRegConfigA, static_cast<std::uint8_t>((config_a() & ~mask) | bits));
  }

  void on_line(const std::string& line) {
    const auto t = tokens(line);
    if (t.empty()) return;
    const std::string& cmd = t[0];
    const std::string arg = t.size() > 1 ? t[1] : std::string();
    if (cmd == "ID?") {
      const char id[4] = {static_cast<char>(chip.peek(kRegIdentA)), static_cast<char>(chip.peek(kRegIdentA + 1)),
                          static_cast<char>(chip.peek(kRegIdentA + 2)), '\0'};
      reply(std::string("#ID HMC5883L-BRIDGE 1.0 SIM CHIP=") + id);
    } else if (cmd == "GAIN" && t.size() == 2) {
      int g = 0;
      try {
        g = std::stoi(arg);
      } catch (const std::exception&) {
      }
      const int gi = hardware::hmc_gain_index(g);
      if (gi < 0) {
        reply("#ERR GAIN " + arg + ": use 1370 1090 820 660 440 390 330 230");
        return;
      }
      write_register(kRegConfigB, static_cast<std::uint8_t>(gi << 5));
      reply("#OK GAIN " + arg);
    } else if (cmd == "RATE" && t.size() == 2) {
      double r = 0;
      try {
        r = std::stod(arg);
      } catch (const std::exception&) {
      }
      if (!(r > 0 && r <= kMaxSimRateHz)) {
        reply("#ERR RATE " + arg + ": use 0.75 1.5 3 7.5 15 30 75");
        return;
      }
      // The simulator samples at any rate up to 1 kHz (faster tests); a chip rate goes to CRA too.
      for (std::size_t i = 0; i < hardware::kHmcRatesHz.size(); ++i) {
        if (hardware::kHmcRatesHz[i] == r) set_config_a(0x1C, static_cast<std::uint8_t>(i << 2));
      }
      rate_hz = r;
      pty.set_tick_period(tick_period_of(r));
      reply("#OK RATE " + arg);
    } else if (cmd == "AVG" && t.size() == 2) {
      const int bits = arg == "1" ? 0 : arg == "2" ? 1 : arg == "4" ? 2 : arg == "8" ? 3 : -1;
      if (bits < 0) {
        reply("#ERR AVG " + arg + ": use 1 2 4 8");
        return;
      }
      set_config_a(0x60, static_cast<std::uint8_t>(bits << 5));
      reply("#OK AVG " + arg);
    } else if (cmd == "BIAS" && t.size() == 2 && (arg == "NORMAL" || arg == "POS" || arg == "NEG")) {
      set_config_a(0x03, arg == "POS" ? 1 : arg == "NEG" ? 2 : 0);
      reply("#OK BIAS " + arg);
    } else if (cmd == "STREAM" && t.size() == 2 && (arg == "ON" || arg == "OFF")) {
      streaming = arg == "ON";
      reply("#OK STREAM " + arg);
    } else {
      reply("#ERR UNKNOWN " + line.substr(0, 40));
    }
  }

  // One measurement and the six data bytes read back over the register interface, as the
  // sketch reads them: X, Z, Y, MSB first. Returned in chip axis order X, Y, Z.
  std::array<std::int32_t, 3> chip_counts() {
    chip.measure_now(0.0);
    chip.i2c_start();
    chip.i2c_write(kRegDataXMsb);
    chip.i2c_start();
    std::array<std::int32_t, 3> xzy{};
    for (auto& v : xzy) {
      const std::uint8_t msb = chip.i2c_read();
      const std::uint8_t lsb = chip.i2c_read();
      v = static_cast<std::int16_t>(static_cast<std::uint16_t>((msb << 8) | lsb));
    }
    chip.i2c_stop();
    std::array<std::int32_t, 3> counts{xzy[0], xzy[2], xzy[1]};
    if (pty.faults().overflow) counts.fill(kHmcOverflow);
    return counts;
  }

  void on_tick() {
    if (!streaming) return;
    const auto chip_xyz = chip_counts();
    if (discard_samples > 0) {
      --discard_samples;
      return;
    }
    std::string line = "S";
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t c = chip_xyz[static_cast<std::size_t>(config.emit_order[k])];
      line += "," + std::to_string(c == kHmcOverflow ? c : config.emit_sign[k] * c);
    }
    reply(config.checksum ? hardware::with_checksum(line) : line);
  }
};

SimSensorDevice::SimSensorDevice(World& world, SimSensorConfig config)
    : impl_(std::make_unique<Impl>(world, std::move(config))) {}

SimSensorDevice::~SimSensorDevice() { stop(); }

void SimSensorDevice::start() {
  Impl* d = impl_.get();
  d->pty.start([d](const std::string& line) { d->on_line(line); }, [d] { d->on_tick(); }, tick_period_of(d->rate_hz));
}

void SimSensorDevice::stop() { impl_->pty.stop(); }
std::string SimSensorDevice::path() const { return impl_->pty.path(); }
void SimSensorDevice::set_faults(const SerialFaults& f) { impl_->pty.set_faults(f); }
SerialFaults SimSensorDevice::faults() const { return impl_->pty.faults(); }
const SimSensorConfig& SimSensorDevice::config() const { return impl_->config; }
void SimSensorDevice::observe_ticks(PtyDevice::TickObserver observer) { impl_->pty.observe_ticks(std::move(observer)); }

}  // namespace helmcal::sim
