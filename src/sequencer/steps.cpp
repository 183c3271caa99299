// The dispatch, one runner per step type, and the small steps; earth_field, sweep, combine and
// calibrate have files of their own.
#include <filesystem>

#include "hardware/hardware_error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/self_test_file.hpp"
#include "sequencer/engine.hpp"
#include "runfolder/json_values.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;
using nlohmann::json;

void Engine::run_step(int index, const Step& step) {
  runfolder::StepDoneRecord done{index, std::string(step.kind()), "", {}, {}};
  // One run_body per step type: a step without one does not compile.
  std::visit([&](const auto& body) { run_body(index, body, done); }, step.body);
  done.time = iso_utc_now(*options_.clock);
  journal_->append(done);
}

void Engine::run_body(int, const CheckStep&, runfolder::StepDoneRecord&) { step_check(); }

void Engine::run_body(int index, const EarthFieldStep& s, runfolder::StepDoneRecord& done) {
  step_earth_field(index, s);
  done.earth_field_ut = earth_field_ut_;
  done.matrix_used_ut_per_a = matrix_used_ut_per_a_;
}

void Engine::run_body(int, const PromptStep& s, runfolder::StepDoneRecord&) { step_prompt(s); }

void Engine::run_body(int index, const SweepStep& s, runfolder::StepDoneRecord&) { step_sweep(index, s); }

void Engine::run_body(int, const SelfTestStep& s, runfolder::StepDoneRecord&) { step_self_test(s); }

void Engine::run_body(int index, const CombineStep& s, runfolder::StepDoneRecord&) { step_combine(index, s); }

void Engine::run_body(int index, const CalibrateStep& s, runfolder::StepDoneRecord&) { step_calibrate(index, s); }

void Engine::run_body(int, const ZeroStep&, runfolder::StepDoneRecord&) {
  ensure_active();
  lab_.supply->set_currents(Vec3::Zero());
  log_->info("coils at zero (outputs on)");
}

void Engine::run_body(int, const WaitStep& s, runfolder::StepDoneRecord&) {
  log_->info("waiting {} ms{}{}", s.duration.count(), s.reason.empty() ? "" : ": ", s.reason);
  sleep_interruptible(s.duration);
}

void Engine::run_body(int index, const PlaybackStep& s, runfolder::StepDoneRecord&) { step_playback(index, s); }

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
    const hardware::MagSample s = m->read_after(options_.clock->now(), Millis(3000));
    log_->info("check: {} answers: ({:.2f}, {:.2f}, {:.2f}) uT at {:.1f} Hz nominal", m->describe(), s.field_ut(0),
               s.field_ut(1), s.field_ut(2), m->rate_hz());
  }
}

void Engine::step_prompt(const PromptStep& s) { confirm(s.message, s.orientation); }

void Engine::step_self_test(const SelfTestStep& st) {
  runfolder::SelfTestFile out;
  if (!lab_.sensor->supports_self_test()) {
    out.detail = lab_.sensor->describe() + " has no self test";
  } else {
    // The bias field adds to whatever is applied: run it with the coils at zero.
    if (outputs_active_) lab_.supply->set_currents(Vec3::Zero());
    const hardware::SelfTestResult r = lab_.sensor->self_test();
    out.supported = true;
    out.passed = r.passed;
    out.positive_bias_counts = r.positive_bias_counts;
    out.negative_bias_counts = r.negative_bias_counts;
    out.detail = r.detail;
  }
  out.time = iso_utc_now(*options_.clock);
  write_file_atomically((fs::path(options_.run_dir) / runfolder::SelfTestFile::kFileName).string(),
                                runfolder::file_text(out));
  log_->info("self test: {} ({})", out.passed ? "passed" : "FAILED", out.detail);
  if (!out.passed && st.required) {
    throw hardware::HardwareError("self test of " + lab_.sensor->describe() + " failed: " + out.detail +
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
