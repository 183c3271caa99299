#pragma once
// A tiny in-test lab: one world (E, K, fixture orientation) behind a fake supply, a fake
// HMC5883L (Table I distortion, optional noise) and a fake reference with an offset. No threads,
// no sleeps: the engine's logic is tested here, the real protocols in tests/integration.
#include <algorithm>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "calibration/constants.hpp"
#include "calibration/inverse_model.hpp"
#include "common/clock.hpp"
#include "hardware/coil_supply.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/magnetometer.hpp"
#include "sequencer/operator_io.hpp"

namespace helmcal::test {

using hardware::Mat3;
using hardware::Orientation;
using hardware::Vec3;

struct FakeWorld {
  Mat3 k = (Mat3() << 40.0, 0.4, -0.2, 0.3, 41.0, 0.5, -0.1, 0.2, 39.0).finished();
  Vec3 earth_ut{20.0, 1.5, 43.5};
  Vec3 current_a = Vec3::Zero();
  bool outputs_on = false;
  Orientation orientation = Orientation::initial;
  long current_sets = 0;  // every accepted set_currents, so a sensor can tell one update from the next
  Clock* clock = &real_clock();  // the engine's: the fake magnetometers stamp their samples with it
  Vec3 centre_ut() const { return earth_ut + (outputs_on ? Vec3(k * current_a) : Vec3::Zero()); }
};

class FakeSupply : public hardware::CoilSupply {
 public:
  explicit FakeSupply(FakeWorld& w) : w_(w) { limits_ = {3.0, 10.0, 0.001}; }
  std::string describe() const override { return "fake supply"; }
  const hardware::SupplyLimits& limits() const override { return limits_; }
  void configure() override { ++configures; }
  void activate() override {
    w_.current_a.setZero();
    w_.outputs_on = true;
    ++activations;
  }
  void deactivate() override {
    w_.current_a.setZero();
    w_.outputs_on = false;
    ++deactivations;
  }
  void set_currents(const Vec3& i) override {
    if (i.cwiseAbs().maxCoeff() > limits_.max_current_a) throw hardware::LimitError("fake supply: over the limit");
    if (!w_.outputs_on && i.norm() > 0) throw hardware::HardwareError("fake supply: current set with outputs off");
    if (fail_after_sets >= 0 && sets >= fail_after_sets) throw hardware::HardwareError("fake supply: tripped");
    w_.current_a = i;
    ++w_.current_sets;
    ++sets;
  }
  Vec3 read_currents() override { return w_.current_a; }
  hardware::SupplyStatus status() override { return {w_.outputs_on, w_.current_a, w_.current_a, {}}; }

  int configures = 0, activations = 0, deactivations = 0, sets = 0;
  int fail_after_sets = -1;

 private:
  FakeWorld& w_;
  hardware::SupplyLimits limits_;
};

class FakeMagnetometer : public hardware::Magnetometer {
 public:
  // sensor: reads R^T (field) through the Table I distortion; reference: field + offset.
  FakeMagnetometer(FakeWorld& w, bool is_sensor, Vec3 offset_ut = Vec3::Zero(), double noise_ut = 0.0)
      : w_(w), sensor_(is_sensor), offset_(offset_ut), noise_(noise_ut) {}
  std::string describe() const override { return sensor_ ? "fake HMC5883L" : "fake reference"; }
  std::string open() override { return sensor_ ? "HMC5883L fake" : "reference fake"; }
  void close() override {}
  void flush() override {}
  hardware::MagSample read(std::chrono::milliseconds timeout) override {
    if (stall_between_updates) {
      // One sample per current update, then a stalled stream: the read fails at once (no sleep),
      // as a real read would after `timeout`.
      if (w_.current_sets == sets_seen_) {
        longest_stalled_read_ms = std::max(longest_stalled_read_ms, static_cast<long>(timeout.count()));
        throw hardware::HardwareError("fake HMC5883L: no sample within the timeout (stream stalled)");
      }
      sets_seen_ = w_.current_sets;
    }
    hardware::MagSample s;
    // Measured as it is read: a fake has no buffer.
    s.time = w_.clock->wall_now();
    s.arrived_after = w_.clock->now();
    Vec3 f = w_.centre_ut();
    if (sensor_) {
      f = hardware::rotation(w_.orientation).transpose() * f;
      f = calibration::distort(calibration::Constants::paper_table1(), f / 60.0) * 60.0;
    } else {
      f += offset_;
    }
    if (noise_ > 0) {
      for (int i = 0; i < 3; ++i) f(i) += noise_ * gauss_(rng_);
    }
    s.field_ut = f;
    for (int i = 0; i < 3; ++i) s.raw[i] = static_cast<int>(f(i) * 10.9);
    ++reads;
    return s;
  }
  hardware::StreamStats stats() const override { return {}; }
  double rate_hz() const override { return 1000.0; }
  bool supports_self_test() const override { return sensor_; }
  hardware::SelfTestResult self_test() override { return {true, Vec3(1, 1, 1), Vec3(-1, -1, -1), "fake"}; }

  int reads = 0;
  bool stall_between_updates = false;
  long longest_stalled_read_ms = 0;  // the longest timeout a read was given while stalled

 private:
  FakeWorld& w_;
  long sets_seen_ = -1;
  bool sensor_;
  Vec3 offset_;
  double noise_;
  std::mt19937_64 rng_{7};
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

class FakeFixture : public hardware::FixtureControl {
 public:
  explicit FakeFixture(FakeWorld& w) : w_(w) {}
  void set_orientation(Orientation o) override {
    if (w_.outputs_on) outputs_on_while_turning = true;
    w_.orientation = o;
    ++turns;
  }
  Orientation orientation() override { return w_.orientation; }
  void place_reference(const Vec3& position_coil_m) override {
    if (w_.outputs_on) outputs_on_while_turning = true;
    reference_places.push_back(position_coil_m);
  }
  std::vector<Vec3> reference_places;
  int turns = 0;
  bool outputs_on_while_turning = false;

 private:
  FakeWorld& w_;
};

}  // namespace helmcal::test
