#pragma once
// Pass-through wrappers around the real drivers that tell a test when the engine enters a phase
// of a campaign (a ramp starts or ends, a sample is read, the fixture turns), so a fault can be
// injected into the simulated lab at exactly that moment. They change nothing on the way: every
// call goes to the real driver, which talks the real protocol to the simulator.
#include <functional>
#include <string>

#include "hardware/coil_supply.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/magnetometer.hpp"

namespace helmcal::reliability {

class ProbeSupply final : public hardware::CoilSupply {
 public:
  using Hook = std::function<void(bool entering, const hardware::Vec3& current_a)>;
  ProbeSupply(hardware::CoilSupply& inner, Hook hook) : inner_(inner), hook_(std::move(hook)) {}
  std::string describe() const override { return inner_.describe(); }
  const hardware::SupplyLimits& limits() const override { return inner_.limits(); }
  void configure() override { inner_.configure(); }
  void activate() override { inner_.activate(); }
  void deactivate() override { inner_.deactivate(); }
  void set_currents(const hardware::Vec3& current_a) override {
    hook_(true, current_a);
    inner_.set_currents(current_a);
    hook_(false, current_a);
  }
  hardware::Vec3 read_currents() override { return inner_.read_currents(); }
  hardware::Vec3 settled_currents() override { return inner_.settled_currents(); }
  hardware::SupplyStatus status() override { return inner_.status(); }

 private:
  hardware::CoilSupply& inner_;
  Hook hook_;
};

class ProbeMagnetometer final : public hardware::Magnetometer {
 public:
  using Hook = std::function<void()>;
  ProbeMagnetometer(hardware::Magnetometer& inner, Hook on_read) : inner_(inner), on_read_(std::move(on_read)) {}
  std::string describe() const override { return inner_.describe(); }
  std::string open() override { return inner_.open(); }
  void close() override { inner_.close(); }
  void flush() override { inner_.flush(); }
  hardware::MagSample read(std::chrono::milliseconds timeout) override {
    on_read_();
    return inner_.read(timeout);
  }
  hardware::MagSample read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout) override {
    on_read_();
    return inner_.read_after(t, timeout);
  }
  hardware::StreamStats stats() const override { return inner_.stats(); }
  double rate_hz() const override { return inner_.rate_hz(); }
  bool supports_self_test() const override { return inner_.supports_self_test(); }
  hardware::SelfTestResult self_test() override { return inner_.self_test(); }

 private:
  hardware::Magnetometer& inner_;
  Hook on_read_;
};

class ProbeFixture final : public hardware::FixtureControl {
 public:
  using Hook = std::function<void(hardware::Orientation)>;
  ProbeFixture(hardware::FixtureControl& inner, Hook hook) : inner_(inner), hook_(std::move(hook)) {}
  void set_orientation(hardware::Orientation o) override {
    hook_(o);
    inner_.set_orientation(o);
  }
  hardware::Orientation orientation() override { return inner_.orientation(); }
  void place_reference(const hardware::Vec3& position_coil_m) override { inner_.place_reference(position_coil_m); }

 private:
  hardware::FixtureControl& inner_;
  Hook hook_;
};

}  // namespace helmcal::reliability
