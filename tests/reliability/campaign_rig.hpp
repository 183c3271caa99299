#pragma once
// A small campaign against an in-process simulated lab (the real drivers over loopback Modbus TCP
// and pseudo-terminals), for the fault matrix: a fast sensor, zero settle, few points. Also the
// checks every fault case ends with: coils at zero with outputs off on the simulated supply,
// measurements.csv holding only complete rows, and after a resume every point exactly once.
#include <fmt/format.h>

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/engine.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/procedure.hpp"
#include "tests/support/engine_options.hpp"
#include "tests/support/fake_operator.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::reliability {

using test_support::BackgroundProcess;
using test_support::ExitStatus;
using test_support::FakeOperator;
using test_support::read_text;
using test_support::TempDir;

using namespace std::chrono_literals;

inline constexpr int kPointsPerSweep = 5;
inline constexpr int kSamplesPerPoint = 2;

// Two sweeps, before and after the turn about z. The estimate's own checks warn only and the
// sweeps use the configured K: on a loaded machine the estimate is sometimes off (see
// docs/reliability.md, known gaps), and these tests are about faults, not the estimate's accuracy.
struct RigProcedure {
  std::string name = "fault-matrix";
  int points = kPointsPerSweep;
  double settle_s = 0.01;
  double sample_timeout_s = 2.0;
};

// `sensors`: the procedure's `sensors:` (e.g. "{adcs: {}, boom: {optional: true}}"); empty: the lab's.
inline std::string campaign_procedure_text(const RigProcedure& p, const std::string& sensors) {
  const std::string sweep = fmt::format("points: {}, samples: {}, settle_s: {}, sample_timeout_s: {}}}\n", p.points,
                                        kSamplesPerPoint, p.settle_s, p.sample_timeout_s);
  return "metadata: {name: " + p.name + "}\n" + (sensors.empty() ? "" : "sensors: " + sensors + "\n") +
         "steps:\n"
         "  - earth_field: {current_a: 0.5, samples: 2, settle_s: 0.05, verify_ut: [[0, 0, 0]], max_error_ut: 5.0,"
         " on_check_failure: warn, matrix: configured}\n"
         "  - prompt: {message: Mount the satellite, orientation: initial}\n"
         "  - sweep: {orientation: initial, " + sweep +
         "  - prompt: {message: Turn it 180 deg about z, orientation: z180}\n"
         "  - sweep: {orientation: z180, " + sweep;
}

inline std::string campaign_procedure_text(const RigProcedure& p = {}) { return campaign_procedure_text(p, ""); }

// The shipped simulated lab, made fast: sensor at 500 Hz, reference at 200 Hz (the Earth-field
// step reads it 8 times, and each flushed read waits for the samples after a skipped one), a
// quick slew.
inline hardware::LabConfig fast_simulated_config() {
  hardware::LabConfig c = hardware::load_lab_config(std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml");
  c.simulation = YAML::Clone(c.simulation);
  c.simulation["sensor"]["rate_hz"] = 500;
  c.simulation["reference"]["rate_hz"] = 200;
  c.simulation["supply"]["slew_a_per_s"] = 2000;
  return c;
}

inline void make_driver_config_fast(hardware::LabConfig& c) {
  c.sensors.front().bridge.rate_hz = 500;
  c.reference.rate_hz = 200;
  c.supply.limits.max_slew_a_per_s = 500;
  // Above what a loaded 2-core machine can starve the simulator's Modbus thread for; the late
  // burst (700 ms) still exceeds it.
  c.supply.link.response_timeout = std::chrono::milliseconds(500);
  c.sensors.front().bridge.open_timeout = std::chrono::milliseconds(3000);
  c.reference.open_timeout = std::chrono::milliseconds(3000);
  // Opening the sensor asks for its identification after a flush, and the flush's skip of a line
  // it may have cut costs the first reply: the driver asks again after command_timeout. 200 ms
  // instead of 500 ms saves 0.3 s per open (two per case) and is still far above the simulated
  // bridge's reply time; no case tests this timeout.
  c.sensors.front().bridge.command_timeout = std::chrono::milliseconds(200);
}

struct RunOutcome {
  sequencer::RunSummary summary;
  std::string error;  // an exception that escaped Engine::run (should not happen)
};

// Runs the campaign once in `run_dir` with the lab's drivers seen through `wrap` (which may put
// probes in front of them).
struct Instruments {
  hardware::CoilSupply* supply;
  hardware::Magnetometer* sensor;
  hardware::Magnetometer* reference;
  hardware::FixtureControl* fixture;
};

inline RunOutcome run_campaign(const sequencer::Procedure& procedure, const hardware::LabConfig& driven,
                               const std::string& run_dir, bool resume, const Instruments& instruments,
                               sequencer::Interrupts& interrupts, FakeOperator& op) {
  sequencer::EngineOptions o = test_support::engine_options(run_dir, op, interrupts);
  o.resume = resume;
  o.config_text = "fault-matrix lab";  // stands for the config file; the same on resume
  o.config_path = "fault-matrix-lab.yaml";
  sequencer::EngineLab lab{instruments.supply, instruments.sensor, instruments.reference, instruments.fixture,
                           driven.coils.matrix_ut_per_a, driven.coils.earth_field_max_ut, {}};
  RunOutcome out;
  try {
    out.summary = sequencer::Engine(procedure, lab, o).run();
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

// The operator's `helmcal run --resume` after fixing the cause: fresh drivers, nothing in front.
inline RunOutcome resume_campaign(const sequencer::Procedure& procedure, const hardware::LabConfig& driven,
                                  const std::string& run_dir) {
  hardware::Lab drivers = sim::make_lab_with_operator(driven);
  sequencer::Interrupts irq;
  FakeOperator op;
  return run_campaign(procedure, driven, run_dir, true,
                      {drivers.supply.get(), &drivers.sensor(), drivers.reference.get(), drivers.fixture.get()}, irq,
                      op);
}

// The simulated supply itself (not the driver's view): outputs off, coils at zero.
inline void expect_coils_safe(sim::SimulatedLab& lab) {
  const auto deadline = std::chrono::steady_clock::now() + 1s;  // the device slews down
  while (lab.supply_state().output_a.cwiseAbs().maxCoeff() > 1e-3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  const sim::SimSupplyState s = lab.supply_state();
  EXPECT_FALSE(s.outputs_on) << "the simulated supply's outputs are still on";
  EXPECT_LT(s.output_a.cwiseAbs().maxCoeff(), 1e-3) << s.output_a.transpose();
  EXPECT_LT(s.setpoint_a.cwiseAbs().maxCoeff(), 1e-3) << s.setpoint_a.transpose();
}

// Every line ends in a newline and every data row has as many fields as the column header.
inline void expect_complete_rows(const std::filesystem::path& csv) {
  if (!std::filesystem::exists(csv)) return;  // the run stopped before its first point
  const std::string text = read_text(csv);
  if (text.empty()) return;
  EXPECT_EQ(text.back(), '\n') << csv << " ends in a partial line";
  std::istringstream in(text);
  std::string line;
  long header_commas = -1;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    const long commas = std::count(line.begin(), line.end(), ',');
    if (header_commas < 0) {
      header_commas = commas;
      continue;
    }
    EXPECT_EQ(commas, header_commas) << csv << ":" << row << " is not a complete row: " << line;
  }
  EXPECT_NO_THROW(runfolder::read_measurements(csv.string()));
}

// After a completed (possibly resumed) run: each point of each sweep exactly once, with all its
// samples.
inline void expect_every_point_once(const std::filesystem::path& csv, int orientations) {
  std::vector<runfolder::MeasurementRow> rows;
  ASSERT_NO_THROW(rows = runfolder::read_measurements(csv.string()));
  std::map<std::pair<std::string, long>, std::set<int>> seen;
  for (const auto& r : rows) {
    const bool fresh = seen[{r.orientation, r.point}].insert(r.sample).second;
    EXPECT_TRUE(fresh) << r.orientation << " point " << r.point << " sample " << r.sample << " twice";
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(orientations * kPointsPerSweep));
  for (const auto& [key, samples] : seen)
    EXPECT_EQ(samples.size(), static_cast<std::size_t>(kSamplesPerPoint)) << key.first << " point " << key.second;
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(orientations * kPointsPerSweep * kSamplesPerPoint));
}

}  // namespace helmcal::reliability
