// The fault matrix's rows for the playback phase (docs/reliability.md): a supply trip, a stalled
// sensor stream and Ctrl-C twice in mid-playback, injected into the simulated lab and run by the
// real engine through the real drivers. Each must end with the coils at zero and the outputs off,
// playback.csv holding only complete rows (no recorded update lost), and after `--resume` every
// update of the profile exactly once. Each case writes its row of the fault matrix to
// fault_matrix/<fault>__playback.md, as fault_matrix_test.cpp does (scripts/fault-matrix.sh).
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <fstream>
#include <mutex>

#include "hardware/assembly/lab_with_operator.hpp"
#include "sequencer/interrupts.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/probes.hpp"
#include "tests/support/csv_rows.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
namespace fs = std::filesystem;

constexpr int kPlaybackUpdates = 12;
constexpr int kUpdatesBeforeTheFault = 4;

enum class PlaybackFault { supply_trip, stalled_stream, sigint_twice };

const char* name(PlaybackFault f) {
  switch (f) {
    case PlaybackFault::supply_trip: return "supply_trip";
    case PlaybackFault::stalled_stream: return "stalled_stream";
    case PlaybackFault::sigint_twice: return "sigint_twice";
  }
  return "?";
}

// The fragment the stopped run's reason must contain.
const char* expected_reason(PlaybackFault f) {
  switch (f) {
    case PlaybackFault::supply_trip: return "trip";
    case PlaybackFault::stalled_stream: return "stalled";
    case PlaybackFault::sigint_twice: return "aborted";
  }
  return "?";
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// The update numbers in playback.csv, every row checked whole (no recorded update lost or cut).
using test_support::csv_first_column;

std::string procedure_text(const fs::path& profile) {
  return "metadata: {name: playback-faults}\n"
         "steps:\n"
         "  - earth_field: {current_a: 0.5, samples: 2, settle_s: 0.05, verify_ut: [[0, 0, 0]], max_error_ut: 5.0,"
         " on_check_failure: warn, matrix: configured}\n"
         "  - playback: {profile: \"" + profile.string() + "\", ambient_samples: 2, sample_timeout_s: 1}\n";
}

const char* description(PlaybackFault f) {
  switch (f) {
    case PlaybackFault::supply_trip: return "over-current trip of the supply (status bit 0) at the 5th update";
    case PlaybackFault::stalled_stream: return "the sensor stream stops (and stays stopped) at the 5th update";
    case PlaybackFault::sigint_twice: return "Ctrl-C twice (SIGINT, SIGINT) at the 5th update";
  }
  return "?";
}

void write_row(PlaybackFault f, const std::string& first_run, bool passed) {
  fs::create_directories("fault_matrix");
  std::ofstream out(std::string("fault_matrix/") + name(f) + "__playback.md");
  std::string observed = first_run;
  for (char& ch : observed)
    if (ch == '|' || ch == '\n') ch = ' ';
  if (observed.size() > 140) observed = observed.substr(0, 137) + "...";
  out << "| " << name(f) << " | playback | " << description(f) << " | stopped safely | " << observed
      << " | `helmcal play --resume`, every update once | " << (passed ? "pass" : "FAIL") << " |\n";
}

class PlaybackFaultMatrix : public ::testing::TestWithParam<PlaybackFault> {};

TEST_P(PlaybackFaultMatrix, CoilsEndAtZeroNoUpdateIsLostAndResumePlaysEachUpdateOnce) {
  const PlaybackFault fault = GetParam();
  TempDir work("playback-faults");
  const fs::path profile = work.path() / "profile.csv";
  {
    std::ofstream out(profile);
    out << "t_s,bx_ut,by_ut,bz_ut\n";
    for (int i = 0; i < kPlaybackUpdates; ++i) out << 0.1 * i << "," << (i % 3) * 5.0 << "," << (i % 2) * 4.0 << ",2\n";
  }
  const sequencer::Procedure procedure = sequencer::parse_procedure(procedure_text(profile), "playback-faults.yaml");
  sim::SimulatedLab lab(fast_simulated_config());
  lab.start();
  hardware::LabConfig driven = lab.lab_config();
  make_driver_config_fast(driven);
  const fs::path run_dir = work.path() / "run";
  fs::create_directories(run_dir);
  const fs::path rows = run_dir / "playback.csv";

  std::string first_run;
  {
    hardware::Lab drivers = sim::make_lab_with_operator(driven);
    std::atomic<bool> fired{false};
    // At an update's set_currents once kUpdatesBeforeTheFault rows are on disk: mid-playback.
    ProbeSupply supply(*drivers.supply, [&](bool entering, const hardware::Vec3&) {
      if (!entering || fired || !fs::exists(rows) || lines_of(rows).size() < 1 + kUpdatesBeforeTheFault) return;
      fired = true;
      switch (fault) {
        case PlaybackFault::supply_trip: lab.supply().trip(0); break;
        case PlaybackFault::stalled_stream: {
          sim::SerialFaults s;
          s.stalled = true;
          lab.set_sensor_faults(s);
          break;
        }
        case PlaybackFault::sigint_twice:
          ::raise(SIGINT);
          ::raise(SIGINT);
          break;
      }
    });
    sequencer::Interrupts irq;
    sequencer::SignalScope signals(irq);
    FakeOperator op;
    const RunOutcome r = run_campaign(procedure, driven, run_dir.string(), false,
                                      {&supply, &drivers.sensor(), drivers.reference.get(), drivers.fixture.get()},
                                      irq, op);
    EXPECT_TRUE(fired) << "the fault was never injected";
    first_run = std::string(sequencer::to_string(r.summary.outcome)) +
                (r.summary.reason.empty() ? "" : ": " + r.summary.reason);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_NE(r.summary.outcome, sequencer::RunState::done);
    EXPECT_NE(r.summary.reason.find(expected_reason(fault)), std::string::npos) << r.summary.reason;
    expect_coils_safe(lab);
    const std::vector<long> before = csv_first_column(rows);
    EXPECT_GE(before.size(), static_cast<std::size_t>(kUpdatesBeforeTheFault));
    EXPECT_LT(before.size(), static_cast<std::size_t>(kPlaybackUpdates));
    lab.set_sensor_faults({});
    lab.supply().clear_faults();
  }

  // The operator fixes the cause and resumes, as `helmcal play --resume` does.
  hardware::Lab drivers = sim::make_lab_with_operator(driven);
  sequencer::Interrupts irq;
  FakeOperator op;
  const RunOutcome r = run_campaign(procedure, driven, run_dir.string(), true,
                                    {drivers.supply.get(), &drivers.sensor(), drivers.reference.get(),
                                     drivers.fixture.get()},
                                    irq, op);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.summary.outcome, sequencer::RunState::done) << r.summary.reason;
  expect_coils_safe(lab);
  std::vector<long> updates = csv_first_column(rows);
  std::sort(updates.begin(), updates.end());
  std::vector<long> each_once(kPlaybackUpdates);
  for (int i = 0; i < kPlaybackUpdates; ++i) each_once[i] = i;
  EXPECT_EQ(updates, each_once);
  write_row(fault, first_run, !HasFailure());
}

INSTANTIATE_TEST_SUITE_P(MidPlayback, PlaybackFaultMatrix,
                         ::testing::Values(PlaybackFault::supply_trip, PlaybackFault::stalled_stream,
                                           PlaybackFault::sigint_twice),
                         [](const ::testing::TestParamInfo<PlaybackFault>& info) { return std::string(name(info.param)); });

}  // namespace
