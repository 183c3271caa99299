// `helmcal play` and `helmcal field` are as safe as `helmcal run`, tried as an operator would on
// the lab the issue was found on: `helmcal simulate` serves three simulated RD6006 and a relay
// board, each on its own Modbus RTU pseudo-terminal, with no device watchdog
// (config/simulated-riden.yaml), and the command drives them as another process. SIGKILL of a
// playback or of a held field leaves its guardian to bring every unit to zero with its output off
// within 2 s, read back by Debian's mbpoll on each unit's port; `play --resume` then plays every
// update once. While a playback or a field holds the lab, a second command (a campaign, a field,
// a playback) is refused, exit 1, naming the holder, leaving no run folder, and the holder goes on.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>

#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "support/shell.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/csv_rows.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
using namespace helmcal::test_support;
namespace fs = std::filesystem;

constexpr int kUpdates = 10;
constexpr auto kSafeWithin = 2s;  // the promise: no current for more than 2 s after any kill

// The update numbers in playback.csv, every row checked whole (no recorded update lost or cut).
using test_support::csv_first_column;

class CoilCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("HELMCAL_RUNTIME_DIR", (dir.path() / "locks").c_str(), 1);  // this test's own locks
    write_yaml(dir.path() / "sim.yaml", fast_sim_config("simulated-riden.yaml", "riden-rd6006.yaml"));
    // One update a second, every field on the same side of the Earth field's cancellation, so
    // that no update reverses a coil: the test is about the kill, not the relays.
    std::ofstream profile(dir.path() / "profile.csv");
    profile << "t_s,bx_ut,by_ut,bz_ut\n";
    for (int i = 0; i < kUpdates; ++i) profile << i << "," << -2.0 * (i % 4) << "," << -1.0 * (i % 3) << "," << -3.0 << "\n";
    profile.close();
    std::ofstream(dir.path() / "procedure.yaml") << campaign_procedure_text({"second-command", 3, 0.02, 2.0});
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    links = endpoints.at("modbus_links").get<std::map<std::string, std::string>>();
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
  }
  void TearDown() override {
    if (!row.empty()) {  // this case's row of the fault matrix (scripts/fault-matrix.sh)
      fs::create_directories("fault_matrix");
      std::ofstream("fault_matrix/" + row_file + ".md") << row << (HasFailure() ? "FAIL" : "pass") << " |\n";
    }
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
    ::unsetenv("HELMCAL_RUNTIME_DIR");
  }

  std::string lab_yaml() const { return (dir.path() / "lab.yaml").string(); }

  std::unique_ptr<BackgroundProcess> start(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> argv{HELMCAL_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    return std::make_unique<BackgroundProcess>(argv, dir.path(), dir.path() / log);
  }
  // `helmcal play` into run_dir, or with `--resume` the playback there continued.
  std::unique_ptr<BackgroundProcess> start_play(const std::string& out_or_resume = "--out") {
    return start({"play", (dir.path() / "profile.csv").string(), "--config", lab_yaml(), "--yes", out_or_resume,
                  run_dir.string()},
                 "play-" + std::to_string(++commands) + ".log");
  }
  std::unique_ptr<BackgroundProcess> start_field(const std::string& hold_s) {
    return start({"field", "-5", "0", "-5", "--config", lab_yaml(), "--hold-s", hold_s},
                 "field-" + std::to_string(++commands) + ".log");
  }

  // Within kSafeWithin of `since` (a bounded wait for the promise, not a benchmark): every unit
  // drives nothing with its output off, by the simulator; then, once the guardian that did it
  // has ended and holds no port, by mbpoll on each unit's own link.
  void expect_every_unit_safe_within_2s(std::chrono::steady_clock::time_point since, const fs::path& guardian_log) {
    sim::SimSupplyState s = control->supply_state();
    while ((s.outputs_on || s.output_a.cwiseAbs().maxCoeff() > 1e-3) && std::chrono::steady_clock::now() < since + kSafeWithin) {
      std::this_thread::sleep_for(5ms);
      s = control->supply_state();
    }
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
    EXPECT_FALSE(s.outputs_on) << "after " << took_s << " s";
    EXPECT_LT(s.output_a.cwiseAbs().maxCoeff(), 1e-3) << s.output_a.transpose();
    std::cout << "[ figure   ] every unit safe " << took_s << " s after the kill\n";  // for docs/reliability.md
    std::string log;
    ASSERT_TRUE(helmcal::testing::eventually(
        [&] {
          log = fs::exists(guardian_log) ? read_text(guardian_log) : "";
          return log.find("made safe") != std::string::npos;
        },
        20s))
        << guardian_log << ":\n" << log;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(guard\[(\d+)\])"))) << log;
    const pid_t guard = std::stoi(m[1]);
    ASSERT_TRUE(helmcal::testing::eventually([&] { return ::kill(guard, 0) != 0; }, 10s)) << "the guardian did not end";
    EXPECT_NE(log.find("ended without a clean exit"), std::string::npos) << log;
    for (const char* link : {"x", "y", "z"}) {
      EXPECT_EQ(riden_iset_and_output(links.at(link)), (std::pair<int, int>{0, 0})) << "unit " << link << ": I-SET, output";
    }
    EXPECT_EQ(control->relay_state().under_current, 0) << "a relay was switched under current";
  }

  // A second command while `holder` holds the lab: exit 1, naming the holder's pid and command
  // (and its run folder, when it has one), having changed nothing.
  void expect_refused(const std::vector<std::string>& args, const BackgroundProcess& holder, const std::string& holder_command,
                      const std::string& holder_run_dir) {
    auto second = start(args, args[0] + "-refused-" + std::to_string(++commands) + ".log");
    const ExitStatus st = second->wait(60s);
    const std::string out = second->output();
    EXPECT_EQ(st.code, 1) << out;
    EXPECT_NE(out.find("in use"), std::string::npos) << out;
    EXPECT_NE(out.find("pid " + std::to_string(holder.pid())), std::string::npos) << out;
    EXPECT_NE(out.find("helmcal " + holder_command), std::string::npos) << out;
    if (!holder_run_dir.empty()) {
      EXPECT_NE(out.find(holder_run_dir), std::string::npos) << out;
    }
    const auto out_dir = std::find(args.begin(), args.end(), "--out");
    if (out_dir != args.end()) {
      EXPECT_FALSE(fs::exists(*(out_dir + 1))) << "a refused command left its run folder";
    }
  }

  bool wait_for_updates(const BackgroundProcess& play, std::size_t updates) {
    return helmcal::testing::eventually(
        [&] { return csv_first_column(run_dir / "playback.csv").size() >= updates || play.exited(); }, 180s) &&
           csv_first_column(run_dir / "playback.csv").size() >= updates;
  }

  void expect_every_update_once() {
    std::vector<long> updates = csv_first_column(run_dir / "playback.csv");
    std::sort(updates.begin(), updates.end());
    std::vector<long> each_once(kUpdates);
    for (int i = 0; i < kUpdates; ++i) each_once[i] = i;
    EXPECT_EQ(updates, each_once);
  }

  TempDir dir{"coil-commands"};
  fs::path run_dir = dir.path() / "run";
  std::unique_ptr<BackgroundProcess> simulator;
  std::unique_ptr<sim::SimControlClient> control;
  std::map<std::string, std::string> links;
  int commands = 0;
  std::string row_file;
  std::string row;
};

TEST_F(CoilCommands, SigkillDuringAPlaybackTheGuardianZeroesEveryUnitAndResumePlaysEveryUpdateOnce) {
  row_file = "sigkill_no_watchdog_per_axis__playback";
  row = "| sigkill_no_watchdog_per_axis | playback (3rd update) | SIGKILL of `helmcal play` against three RD6006 and a "
        "relay board, each on its own RTU link, no device watchdog | stopped; the guardian brings every unit to zero, "
        "output off, within 2 s (mbpoll on each port) | killed; guardian made safe | `helmcal play --resume`, every "
        "update once | ";
  auto play = start_play();
  ASSERT_TRUE(wait_for_updates(*play, 3)) << play->output();
  EXPECT_NE(play->output().find("guardian started"), std::string::npos) << play->output();
  EXPECT_TRUE(control->supply_state().outputs_on) << "the kill did not land mid-playback";
  play->signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  EXPECT_EQ(play->wait(5s).signal, SIGKILL);
  expect_every_unit_safe_within_2s(killed_at, run_dir / "guardian.log");
  EXPECT_NE(read_text(run_dir / "journal.jsonl").find("\"event\":\"guardian\""), std::string::npos);
  EXPECT_GE(csv_first_column(run_dir / "playback.csv").size(), 3u);
  auto resumed = start_play("--resume");
  EXPECT_EQ(resumed->wait(240s).code, 0) << resumed->output();
  expect_every_update_once();
}

TEST_F(CoilCommands, ASecondCommandIsRefusedDuringAPlaybackAndThePlaybackGoesOn) {
  row_file = "second_command__playback";
  row = "| second_command | playback | `helmcal run`, `helmcal field` and a second `helmcal play` on the same lab "
        "while `helmcal play` plays | refused, exit 1, naming pid, command and run folder | done, unaffected | every "
        "update once | ";
  auto play = start_play();
  ASSERT_TRUE(wait_for_updates(*play, 2)) << play->output();
  expect_refused({"run", (dir.path() / "procedure.yaml").string(), "--config", lab_yaml(), "--yes", "--out",
                  (dir.path() / "refused-run").string()},
                 *play, "play", run_dir.string());
  expect_refused({"field", "1", "2", "3", "--config", lab_yaml(), "--hold-s", "0"}, *play, "play", run_dir.string());
  expect_refused({"play", (dir.path() / "profile.csv").string(), "--config", lab_yaml(), "--yes", "--out",
                  (dir.path() / "refused-play").string()},
                 *play, "play", run_dir.string());
  EXPECT_EQ(play->wait(240s).code, 0) << play->output();
  expect_every_update_once();
}

TEST_F(CoilCommands, SigkillOfAHeldFieldTheGuardianZeroesEveryUnit) {
  row_file = "sigkill_no_watchdog_per_axis__field";
  row = "| sigkill_no_watchdog_per_axis | `helmcal field` holding | SIGKILL of `helmcal field` against three RD6006 and "
        "a relay board, no device watchdog | the guardian brings every unit to zero, output off, within 2 s (mbpoll on "
        "each port); its log beside the locks | killed; guardian made safe | nothing to resume | ";
  auto field = start_field("600");
  ASSERT_TRUE(field->wait_for_output("holding", 120s)) << field->output();
  EXPECT_NE(field->output().find("guardian started"), std::string::npos) << field->output();
  EXPECT_TRUE(control->supply_state().outputs_on);
  field->signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  EXPECT_EQ(field->wait(5s).signal, SIGKILL);
  expect_every_unit_safe_within_2s(killed_at, dir.path() / "locks" / "guardian.log");
}

TEST_F(CoilCommands, ASecondCommandIsRefusedWhileAFieldIsHeldAndTheFieldGoesOn) {
  row_file = "second_command__field";
  row = "| second_command | `helmcal field` holding | `helmcal play` and `helmcal run` on the same lab while `helmcal "
        "field` holds | refused, exit 1, naming pid and command | held until its time, then ramped to zero | - | ";
  auto field = start_field("20");
  ASSERT_TRUE(field->wait_for_output("holding", 120s)) << field->output();
  expect_refused({"play", (dir.path() / "profile.csv").string(), "--config", lab_yaml(), "--yes", "--out",
                  (dir.path() / "refused-play").string()},
                 *field, "field", "");
  expect_refused({"run", (dir.path() / "procedure.yaml").string(), "--config", lab_yaml(), "--yes", "--out",
                  (dir.path() / "refused-run").string()},
                 *field, "field", "");
  EXPECT_TRUE(control->supply_state().outputs_on) << "a refused command touched the coils";
  EXPECT_EQ(field->wait(120s).code, 0) << field->output();
  EXPECT_NE(field->output().find("ramped to zero, outputs off"), std::string::npos) << field->output();
  for (const char* link : {"x", "y", "z"}) {
    EXPECT_EQ(riden_iset_and_output(links.at(link)), (std::pair<int, int>{0, 0})) << "unit " << link << ": I-SET, output";
  }
}

}  // namespace
