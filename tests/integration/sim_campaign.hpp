#pragma once
// Runs procedures against the real simulated lab in this process: real drivers over loopback
// Modbus TCP and pseudo-terminals (tests/integration/sim-fast.yaml: fast streams, same physics).
#include <filesystem>
#include <functional>
#include <string>

#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/engine.hpp"
#include "tests/support/engine_options.hpp"
#include "tests/support/fake_operator.hpp"

namespace helmcal::test {

class SimCampaign {
 public:
  // Another lab config (a variant of sim-fast.yaml) with `config_path`.
  explicit SimCampaign(std::string config_path = std::string(HELMCAL_SOURCE_DIR) +
                                                 "/tests/integration/sim-fast.yaml")
      : config_path_(std::move(config_path)),
        config_(hardware::load_lab_config(config_path_)),
        sim_(config_) {
    op_.resume_answer = false;  // confirms every prompt; a pause is answered with abort
    sim_.start();
  }
  sim::SimulatedLab& sim() { return sim_; }
  const hardware::LabConfig& config() const { return config_; }

  sequencer::RunSummary run(const sequencer::Procedure& p, const std::string& dir, bool resume,
                            sequencer::Interrupts& irq, std::function<void(int, long)> hook = {}) {
    hardware::Lab lab = sim::make_lab_with_operator(sim_.lab_config());
    sequencer::EngineLab el{lab.supply.get(), &lab.sensor(), lab.reference.get(), lab.fixture.get(),
                            config_.coils.matrix_ut_per_a, config_.coils.earth_field_max_ut, {}};
    for (const auto& s : lab.sensors) el.sensors.push_back({s.name, s.device.get()});
    el.monitor = lab.monitor.get();
    if (config_.monitor) {
      el.monitor_position_m = config_.monitor->position_m;
      // `use: reference`: the reference itself, moved by the simulated operator (as the session lends it).
      el.monitor_is_reference = config_.monitor->is_reference;
      if (el.monitor_is_reference) el.monitor = el.reference;
    }
    sequencer::EngineOptions o = test_support::engine_options(dir, op_, irq);
    o.resume = resume;
    o.config_text = "sim-fast";
    o.config_path = config_path_;
    o.after_point = std::move(hook);
    sequencer::Engine engine(p, el, o);
    sequencer::RunSummary s = engine.run();
    for (const auto& s : lab.sensors) s.device->close();
    if (lab.reference) lab.reference->close();
    if (lab.monitor) lab.monitor->close();
    return s;
  }

 private:
  std::string config_path_;
  hardware::LabConfig config_;
  sim::SimulatedLab sim_;
  test_support::FakeOperator op_;
};

}  // namespace helmcal::test
