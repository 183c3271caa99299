// Faults on one link of several, through whole campaigns: the simulated lab with one Riden unit
// per axis and a relay board, each on its own Modbus RTU pseudo-terminal (config/simulated-riden.yaml,
// simulation.supply.topology: per_axis), driven through presets/riden-rd6006.yaml by the real
// engine and drivers. One unit is unplugged mid-ramp, answers late, or is another model; each case
// states its outcome, ends with every unit that can be reached at zero with its output off, and
// (after the operator's fix and a resume) every point recorded once. Rows go to fault_matrix/ as
// the other fault-matrix cases' do (scripts/fault-matrix.sh).
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <mutex>

#include "hardware/assembly/lab_with_operator.hpp"
#include "sequencer/interrupts.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/probes.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
namespace fs = std::filesystem;

enum class LinkFault { unplugged, late, other_model };

struct LinkCase {
  LinkFault fault;
  int link;  // 0 x, 1 y, 2 z
};

const char* name(LinkFault f) {
  switch (f) {
    case LinkFault::unplugged: return "unit_unplugged";
    case LinkFault::late: return "unit_late";
    case LinkFault::other_model: return "unit_other_model";
  }
  return "?";
}

std::string case_name(const LinkCase& c) {
  return std::string(name(c.fault)) + "__link_" + sim::PerAxisSupply::kLinkNames[c.link];
}

// The shipped Riden lab, made fast: the sensor at 500 Hz, the reference at 200 Hz; the units'
// links unpaced (pacing is exercised by the dry run in per_axis_dry_run_test.cpp), 300 ms timeout
// as the preset has it.
hardware::LabConfig fast_riden_config() {
  hardware::LabConfig c = hardware::load_lab_config(std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-riden.yaml");
  c.simulation = YAML::Clone(c.simulation);
  c.simulation["sensor"]["rate_hz"] = 500;
  c.simulation["reference"]["rate_hz"] = 200;
  return c;
}

void make_driver_config_fast_per_link(hardware::LabConfig& c) {
  make_driver_config_fast(c);
  for (auto& [link_name, link] : c.supply.links) {
    link.max_requests_per_s = 0;
    link.response_timeout = std::chrono::milliseconds(300);
  }
  c.supply.limits.max_slew_a_per_s = 100;
}

// Every unit that can be reached: I-SET 0 and output off, as the units themselves hold it.
void expect_units_safe(sim::SimulatedLab& lab, int unreachable = -1) {
  for (int axis = 0; axis < 3; ++axis) {
    if (axis == unreachable) continue;
    const auto& u = lab.per_axis_supply().unit(axis);
    EXPECT_FALSE(u.output_on()) << "unit " << "xyz"[axis] << " output still on";
    EXPECT_EQ(u.i_set_a(), 0.0) << "unit " << "xyz"[axis];
  }
  EXPECT_EQ(lab.relay_state().under_current, 0) << "a relay switched under current";
}

class PerAxisFaultMatrix : public ::testing::TestWithParam<LinkCase> {};

TEST_P(PerAxisFaultMatrix, OneLinkOfSeveralEndsSafeAndResumable) {
  const LinkCase c = GetParam();
  const sequencer::Procedure procedure = sequencer::parse_procedure(campaign_procedure_text(), "fault-matrix.yaml");
  sim::SimulatedLab lab(fast_riden_config());
  lab.start();
  sim::PerAxisSupply& units = lab.per_axis_supply();
  hardware::LabConfig driven = lab.lab_config();
  make_driver_config_fast_per_link(driven);
  TempDir run_dir("per-axis-matrix");

  std::string expected;  // the row's "expected" column
  std::string first_run;
  std::thread clearer;
  {
    hardware::Lab drivers = sim::make_lab_with_operator(driven);
    std::atomic<bool> fired{false};
    std::mutex m;
    int sensor_reads = 0;
    if (c.fault == LinkFault::other_model) {
      units.unit(c.link).set_model_id(60121);  // an RD6012 plugged in where an RD6006 belongs
      fired = true;
    }
    ProbeSupply supply(*drivers.supply, [&](bool entering, const hardware::Vec3&) {
      std::lock_guard lock(m);
      // Mid-ramp of the third point of the first sweep.
      if (!entering || sensor_reads < 2 * kSamplesPerPoint || fired.exchange(true)) return;
      if (c.fault == LinkFault::unplugged) {
        units.set_unplugged(c.link, true);  // stays unplugged until the operator replugs it
      } else if (c.fault == LinkFault::late) {
        sim::ModbusFaults late;
        late.late_probability = 1.0;
        late.late_ms = 500;  // beyond the 300 ms timeout, for 300 ms
        units.set_faults(c.link, late);
        clearer = std::thread([&units, link = c.link] {
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          units.set_faults(link, {});
        });
      }
    });
    ProbeMagnetometer sensor(drivers.sensor(), [&] {
      std::lock_guard lock(m);
      ++sensor_reads;
    });
    sequencer::Interrupts irq;
    FakeOperator op;
    const long relay_switches_before = lab.relay_state().switches;
    const RunOutcome r = run_campaign(procedure, driven, run_dir.path().string(), false,
                                      {&supply, &sensor, drivers.reference.get(), drivers.fixture.get()}, irq, op);
    if (clearer.joinable()) clearer.join();
    EXPECT_TRUE(fired) << "the probe never reached the ramp";
    EXPECT_TRUE(r.error.empty()) << "exception escaped the engine: " << r.error;
    first_run = std::string(sequencer::to_string(r.summary.outcome)) +
                (r.summary.reason.empty() ? "" : ": " + r.summary.reason);
    const std::string link_name = sim::PerAxisSupply::kLinkNames[c.link];
    switch (c.fault) {
      case LinkFault::unplugged:
        expected = "stopped; the other units ramped to zero and off; the unplugged one named (it keeps its output, "
                   "as a Riden without a watchdog does)";
        EXPECT_NE(r.summary.outcome, sequencer::RunState::done) << first_run;
        EXPECT_NE(r.summary.reason.find("link " + link_name), std::string::npos) << first_run;
        expect_units_safe(lab, c.link);
        EXPECT_TRUE(units.unit(c.link).output_on()) << "the unplugged unit cannot have been reached";
        break;
      case LinkFault::late:
        expected = "recovered (retries)";
        EXPECT_EQ(r.summary.outcome, sequencer::RunState::done) << first_run;
        EXPECT_GT(units.stats(c.link).late, 0u) << "the fault was exercised";
        expect_units_safe(lab);
        break;
      case LinkFault::other_model:
        expected = "refused at activation, nothing written on any link; the message names the model id and the preset "
                   "that fits";
        EXPECT_NE(r.summary.outcome, sequencer::RunState::done) << first_run;
        EXPECT_NE(r.summary.reason.find("model id 60121"), std::string::npos) << first_run;
        EXPECT_NE(r.summary.reason.find("presets/riden-rd6012.yaml"), std::string::npos) << first_run;
        for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(units.unit(axis).writes(), 0) << "xyz"[axis] << " was written";
        EXPECT_EQ(lab.relay_state().switches, relay_switches_before) << "a relay was switched";
        break;
    }
    expect_complete_rows(run_dir.path() / "measurements.csv");
  }

  // The operator replugs the unit, or plugs in the right model, and resumes.
  units.set_unplugged(c.link, false);
  units.set_faults(c.link, {});
  units.unit(c.link).set_model_id(60062);
  bool resumed = false;
  if (!HasFailure() && read_text(run_dir.path() / "run.json").find("\"done\"") == std::string::npos) {
    resumed = true;
    const RunOutcome r = resume_campaign(procedure, driven, run_dir.path().string());
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.summary.outcome, sequencer::RunState::done) << r.summary.reason;
  }
  expect_units_safe(lab);
  if (!HasFailure()) expect_every_point_once(run_dir.path() / "measurements.csv", 2);

  fs::create_directories("fault_matrix");
  std::string observed = first_run;
  for (char& ch : observed)
    if (ch == '|' || ch == '\n') ch = ' ';
  if (observed.size() > 140) observed = observed.substr(0, 137) + "...";
  const char* injected = c.fault == LinkFault::unplugged ? "unit unplugged mid-ramp (no reply on its RTU link)"
                         : c.fault == LinkFault::late    ? "unit's replies 500 ms late (timeout 300 ms) for 300 ms mid-ramp"
                                                         : "unit answers model id 60121 (an RD6012) to the RD6006 map";
  std::ofstream("fault_matrix/per_axis_" + case_name(c) + ".md")
      << "| " << name(c.fault) << " | link " << sim::PerAxisSupply::kLinkNames[c.link] << " of x, y, z, relay | "
      << injected << " | " << expected << " | " << observed << " | "
      << (resumed ? "replugged, resumed, every point once" : "complete, every point once") << " | "
      << (HasFailure() ? "FAIL" : "pass") << " |\n";
}

INSTANTIATE_TEST_SUITE_P(Links, PerAxisFaultMatrix,
                         ::testing::Values(LinkCase{LinkFault::unplugged, 1}, LinkCase{LinkFault::late, 2},
                                           LinkCase{LinkFault::other_model, 0}),
                         [](const ::testing::TestParamInfo<LinkCase>& info) { return case_name(info.param); });

}  // namespace
