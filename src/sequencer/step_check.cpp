// check and self_test: the instruments answer, and the sensor's own bias test passes.
#include <filesystem>

#include "common/durable_file.hpp"
#include "hardware/hardware_error.hpp"
#include "runfolder/self_test_file.hpp"
#include "sequencer/step_runners.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

void run_check(StepContext& ctx) {
  hardware::CoilSupply& supply = *ctx.lab.supply;
  const hardware::SupplyStatus st = supply.status();
  if (!st.faults.empty()) {
    std::string faults;
    for (const auto& f : st.faults) faults += (faults.empty() ? "" : ", ") + f;
    throw hardware::HardwareError(supply.describe() + " reports faults: " + faults +
                                  ": clear them at the supply (interlock, temperature) and run again");
  }
  ctx.log.info("check: supply answers, outputs {}, readback ({:.4f}, {:.4f}, {:.4f}) A", st.outputs_on ? "on" : "off",
               st.readback_a(0), st.readback_a(1), st.readback_a(2));
  for (hardware::Magnetometer* m : {ctx.lab.sensor, ctx.lab.reference}) {
    if (!m) continue;
    const hardware::MagSample s = m->read_after(ctx.clock.now(), Millis(3000));
    ctx.log.info("check: {} answers: ({:.2f}, {:.2f}, {:.2f}) uT at {:.1f} Hz nominal", m->describe(), s.field_ut(0),
                 s.field_ut(1), s.field_ut(2), m->rate_hz());
  }
}

void run_self_test(const SelfTestStep& step, StepContext& ctx) {
  hardware::Magnetometer& sensor = *ctx.lab.sensor;
  runfolder::SelfTestFile out;
  if (!sensor.supports_self_test()) {
    out.detail = sensor.describe() + " has no self test";
  } else {
    // The bias field adds to whatever is applied: run it with the coils at zero.
    if (ctx.control.outputs_are_on()) ctx.lab.supply->set_currents(Vec3::Zero());
    const hardware::SelfTestResult r = sensor.self_test();
    out.supported = true;
    out.passed = r.passed;
    out.positive_bias_counts = r.positive_bias_counts;
    out.negative_bias_counts = r.negative_bias_counts;
    out.detail = r.detail;
  }
  out.time = iso_utc_now(ctx.clock);
  write_file_atomically((std::filesystem::path(ctx.run_dir) / runfolder::SelfTestFile::kFileName).string(),
                        runfolder::file_text(out));
  ctx.log.info("self test: {} ({})", out.passed ? "passed" : "FAILED", out.detail);
  if (!out.passed && step.required) {
    throw hardware::HardwareError("self test of " + sensor.describe() + " failed: " + out.detail +
                                  ": check the sensor's supply and wiring (or set required: false)");
  }
}

}  // namespace helmcal::sequencer
