// check and self_test: the instruments answer, and each sensor's own bias test passes.
#include <filesystem>

#include "common/durable_file.hpp"
#include "hardware/hardware_error.hpp"
#include "runfolder/self_test_file.hpp"
#include "sequencer/sensor_files.hpp"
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
  std::vector<hardware::Magnetometer*> magnetometers;
  for (const SensorUnderTest& sensor : ctx.lab.all_sensors()) magnetometers.push_back(sensor.device);
  magnetometers.push_back(ctx.lab.reference);
  for (hardware::Magnetometer* m : magnetometers) {
    if (!m) continue;
    const hardware::MagSample s = m->read_after(ctx.clock.now(), Millis(3000));
    ctx.log.info("check: {} answers: ({:.2f}, {:.2f}, {:.2f}) uT at {:.1f} Hz nominal", m->describe(), s.field_ut(0),
                 s.field_ut(1), s.field_ut(2), m->rate_hz());
  }
}

namespace {

void self_test_one(const SelfTestStep& step, const SensorUnderTest& under_test, StepContext& ctx) {
  hardware::Magnetometer& sensor = *under_test.device;
  const std::vector<SensorUnderTest> sensors = ctx.lab.all_sensors();
  const std::string who = sensors.size() > 1 ? "self test of sensor " + under_test.name : "self test";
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
  write_sensor_file(ctx.run_dir, sensors, under_test.name, runfolder::SelfTestFile::kFileName, runfolder::file_text(out));
  ctx.log.info("{}: {} ({})", who, out.passed ? "passed" : (out.supported ? "FAILED" : "not run"), out.detail);
  // A sensor with no self test (a line-format magnetometer) cannot fail one: it is recorded as
  // not run, and only a test that ran and failed stops a required step.
  if (!out.passed && step.required && out.supported) {
    throw hardware::HardwareError(who + " of " + sensor.describe() + " failed: " + out.detail +
                                  ": check the sensor's supply and wiring (or set required: false)");
  }
}

}  // namespace

void run_self_test(const SelfTestStep& step, StepContext& ctx) {
  for (const SensorUnderTest& sensor : ctx.lab.all_sensors()) self_test_one(step, sensor, ctx);
}

}  // namespace helmcal::sequencer
