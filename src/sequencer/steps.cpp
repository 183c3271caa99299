// The small steps and the dispatch; earth_field, sweep, combine and calibrate have files of their own.
#include <filesystem>

#include "hardware/hardware_error.hpp"
#include "common/durable_file.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/json_eigen.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;
using nlohmann::json;

void Engine::run_step(int index, const Step& step) {
  runfolder::StepDoneRecord done{index, step.kind, "", {}, {}};
  std::visit(
      [&](const auto& body) {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, CheckStep>) {
          step_check();
        } else if constexpr (std::is_same_v<T, EarthFieldStep>) {
          step_earth_field(index, body);
          done.earth_field_ut = earth_field_ut_;
          done.matrix_used_ut_per_a = matrix_used_ut_per_a_;
        } else if constexpr (std::is_same_v<T, PromptStep>) {
          step_prompt(body);
        } else if constexpr (std::is_same_v<T, SweepStep>) {
          step_sweep(index, body);
        } else if constexpr (std::is_same_v<T, SelfTestStep>) {
          step_self_test(body);
        } else if constexpr (std::is_same_v<T, CombineStep>) {
          step_combine(index, body);
        } else if constexpr (std::is_same_v<T, CalibrateStep>) {
          step_calibrate(index, body);
        } else if constexpr (std::is_same_v<T, ZeroStep>) {
          ensure_active();
          lab_.supply->set_currents(Vec3::Zero());
          log_->info("coils at zero (outputs on)");
        } else if constexpr (std::is_same_v<T, WaitStep>) {
          log_->info("waiting {} ms{}{}", body.duration.count(), body.reason.empty() ? "" : ": ", body.reason);
          sleep_interruptible(body.duration);
        }
      },
      step.body);
  done.time = iso_utc_now();
  journal_->append(done);
}

void Engine::step_check() {
  const hardware::SupplyStatus st = lab_.supply->status();
  if (!st.faults.empty()) {
    std::string faults;
    for (const auto& f : st.faults) faults += (faults.empty() ? "" : ", ") + f;
    throw hardware::HardwareError(lab_.supply->describe() + " reports faults: " + faults +
                                  ": clear them at the supply (interlock, temperature) and run again");
  }
  log_->info("check: supply answers, outputs {}, readback ({:.4f}, {:.4f}, {:.4f}) A", st.outputs_on ? "on" : "off",
             st.readback_a(0), st.readback_a(1), st.readback_a(2));
  for (hardware::Magnetometer* m : {lab_.sensor, lab_.reference}) {
    if (!m) continue;
    m->flush();
    const hardware::MagSample s = m->read(Millis(3000));
    log_->info("check: {} answers: ({:.2f}, {:.2f}, {:.2f}) uT at {:.1f} Hz nominal", m->describe(), s.field_ut(0),
               s.field_ut(1), s.field_ut(2), m->rate_hz());
  }
}

void Engine::step_prompt(const PromptStep& s) { confirm(s.message, s.orientation); }

void Engine::step_self_test(const SelfTestStep& st) {
  json out;
  if (!lab_.sensor->supports_self_test()) {
    out = {{"supported", false}, {"passed", false}, {"detail", lab_.sensor->describe() + " has no self test"}};
  } else {
    // The bias field adds to whatever is applied: run it with the coils at zero.
    if (outputs_active_) lab_.supply->set_currents(Vec3::Zero());
    const hardware::SelfTestResult r = lab_.sensor->self_test();
    out = {{"supported", true},
           {"passed", r.passed},
           {"positive_bias_counts", to_json_array(r.positive_bias_counts)},
           {"negative_bias_counts", to_json_array(r.negative_bias_counts)},
           {"detail", r.detail}};
  }
  out["time"] = iso_utc_now();
  write_file_atomically((fs::path(options_.run_dir) / "self_test.json").string(), out.dump(2) + "\n");
  const bool passed = out["passed"].get<bool>();
  log_->info("self test: {} ({})", passed ? "passed" : "FAILED", out["detail"].get<std::string>());
  if (!passed && st.required) {
    throw hardware::HardwareError("self test of " + lab_.sensor->describe() + " failed: " +
                                  out["detail"].get<std::string>() +
                                  ": check the sensor's supply and wiring (or set required: false)");
  }
}

std::optional<CalibrateStep> Engine::calibrate_options_after(int index) const {
  for (std::size_t i = static_cast<std::size_t>(index) + 1; i < procedure_.steps.size(); ++i) {
    if (const auto* c = std::get_if<CalibrateStep>(&procedure_.steps[i].body)) return *c;
  }
  return std::nullopt;
}

}  // namespace helmcal::sequencer
