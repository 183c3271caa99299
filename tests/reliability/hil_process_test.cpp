// `helmcal hil` as a process, against the simulated lab served by another (`helmcal simulate`),
// driven by a real TCP client through the protocol (docs/hil.md):
// - a field set is the field the reference reads; a malformed line, an unknown message and a field
//   out of reach are each answered with an error naming it, nothing applied, the session going on;
// - a client that goes silent, or goes, gets the coils ramped to zero and the outputs off, and the
//   server takes the next client; a wrong token closes the connection;
// - SIGKILL of `helmcal hil` with a field applied leaves the guardian to bring the supply to zero;
// - a supply trip mid-session is a `fault` reply, the coils at zero and exit 1, every set recorded.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <thread>

#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/hil_rig.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/subprocess.hpp"

namespace hil_process_test {

using namespace helmcal;
using namespace helmcal::reliability;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;
using helmcal::hardware::Vec3;

Vec3 vec_of(const json& j) { return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()); }

TEST_F(HilProcess, AFieldSetIsTheFieldTheReferenceReadsAndBadLinesApplyNothing) {
  ASSERT_NO_FATAL_FAILURE(start_hil());
  auto c = client("test");
  c->send({{"type", "subscribe"}, {"instruments", {"reference"}}});
  const Vec3 field_ut(10.0, -5.0, 20.0);
  c->send({{"type", "set"}, {"id", "c-1"}, {"t_s", 0.0}, {"field_ut", {field_ut(0), field_ut(1), field_ut(2)}}});
  const auto applied = c->reply_of("applied");
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->at("id"), "c-1");
  const double applied_t_s = applied->at("applied_t_s").get<double>();
  // The reference's samples from 0.1 s after the set (the coils' L/R is 5 ms), averaged.
  Vec3 sum = Vec3::Zero();
  int n = 0;
  while (n < 10) {
    const auto sample = c->reply_of("sample");
    ASSERT_TRUE(sample.has_value()) << "the reference's samples stopped after " << n;
    EXPECT_EQ(sample->at("instrument"), "reference");
    if (sample->at("t_s").get<double>() < applied_t_s + 0.1) continue;
    sum += vec_of(sample->at("field_ut"));
    ++n;
  }
  const Vec3 read_ut = sum / n;
  EXPECT_LT((read_ut - field_ut).cwiseAbs().maxCoeff(), 0.5) << read_ut.transpose();
  c->send({{"type", "subscribe"}, {"instruments", json::array()}});

  const Vec3 setpoint_a = control->supply_state().setpoint_a;
  c->send_line("this is not json");
  auto e = c->reply_of("error");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->at("code"), "malformed");
  c->send({{"type", "launch"}});
  e = c->reply_of("error");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->at("code"), "unknown_type");
  EXPECT_NE(e->at("message").get<std::string>().find("launch"), std::string::npos);
  c->send({{"type", "set"}, {"id", "c-2"}, {"t_s", 0.1}, {"field_ut", {0.0, 0.0, 400.0}}});
  e = c->reply_of("error");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->at("code"), "out_of_reach");
  EXPECT_EQ(e->at("id"), "c-2");
  EXPECT_NE(e->at("message").get<std::string>().find("max_current_a"), std::string::npos);
  EXPECT_LT((control->supply_state().setpoint_a - setpoint_a).cwiseAbs().maxCoeff(), 1e-3) << "a refused set moved the coils";
  c->send({{"type", "status"}});
  const auto status = c->reply_of("status");
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->at("updates"), 1);
  EXPECT_EQ(status->at("refused"), 3);
  EXPECT_EQ(status->at("state"), "applied");
  EXPECT_NE(status->at("last_error").get<std::string>().find("max_current_a"), std::string::npos);
}

TEST_F(HilProcess, ASilentOrGoneClientGetsTheCoilsToZeroAndAWrongTokenIsClosed) {
  row_file = "hil_client";
  rows = {"| hil_client_silent | `helmcal hil` serving, a field applied | the client sends nothing for "
          "hil.client_timeout_ms (500 ms) | the connection closed, the coils ramped to zero, outputs off; the next "
          "client served | closed; coils at zero | the next client served | ",
          "| hil_client_gone | `helmcal hil` serving, a field applied | the client closes its connection | the coils "
          "ramped to zero, outputs off; the next client served | coils at zero | the next client served | ",
          "| hil_wrong_token | `helmcal hil` serving | a client's hello with a wrong token | the connection closed, "
          "nothing applied, the token not logged | closed | the next client served | "};
  ASSERT_NO_FATAL_FAILURE(start_hil());
  {
    auto silent = client("silent");
    silent->send({{"type", "set"}, {"id", "s-1"}, {"t_s", 0.0}, {"field_ut", {-10.0, 5.0, 15.0}}});
    ASSERT_TRUE(silent->reply_of("applied").has_value());
    EXPECT_TRUE(control->supply_state().outputs_on);
    // Then nothing: after hil.client_timeout_ms (500 ms) the server closes it and zeroes the coils.
    EXPECT_TRUE(coils_at_zero_with_outputs_off(10s)) << control->supply_state().output_a.transpose();
    EXPECT_FALSE(silent->read_line(5s).has_value());
    EXPECT_TRUE(silent->closed_by_server());
  }
  {
    auto gone = client("gone");
    gone->send({{"type", "set"}, {"id", "g-1"}, {"t_s", 0.0}, {"field_ut", {5.0, 5.0, 5.0}}});
    ASSERT_TRUE(gone->reply_of("applied").has_value());
    EXPECT_TRUE(control->supply_state().outputs_on);
    gone->close();
    EXPECT_TRUE(coils_at_zero_with_outputs_off(10s)) << control->supply_state().output_a.transpose();
  }
  {
    HilLineClient intruder(endpoint);
    ASSERT_TRUE(intruder.connected());
    intruder.send({{"type", "hello"}, {"token", std::string(32, '0')}});
    const auto e = intruder.reply_of("error");
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->at("code"), "token");
    EXPECT_FALSE(intruder.read_line(5s).has_value());
    EXPECT_TRUE(intruder.closed_by_server());
  }
  auto next = client("next");  // the server still serves
  next->send({{"type", "status"}});
  const auto status = next->reply_of("status");
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->at("timeouts"), 1);
  const std::string log = test_support::read_text(run_dir / "campaign.log");
  EXPECT_NE(log.find("silent for 500 ms"), std::string::npos) << log;
  EXPECT_EQ(log.find(endpoint.token), std::string::npos) << "the token was logged";
}

TEST_F(HilProcess, SigkillWithAFieldAppliedLeavesTheGuardianToZeroTheCoils) {
  row_file = "hil_sigkill";
  rows = {"| sigkill_no_watchdog | `helmcal hil` serving, a field applied | SIGKILL of `helmcal hil` (the simulated "
          "supply, `guardian: always`) | the guardian brings the coils to zero, outputs off | killed; guardian made "
          "safe | a new session (hil keeps no state to resume) | "};
  ASSERT_NO_FATAL_FAILURE(start_hil());
  auto c = client("killed");
  c->send({{"type", "set"}, {"id", "k-1"}, {"t_s", 0.0}, {"field_ut", {20.0, 10.0, -10.0}}});
  ASSERT_TRUE(c->reply_of("applied").has_value());
  ASSERT_TRUE(control->supply_state().outputs_on);
  hil->signal(SIGKILL);
  EXPECT_EQ(hil->wait(5s).signal, SIGKILL);
  EXPECT_TRUE(coils_at_zero_with_outputs_off(10s)) << control->supply_state().output_a.transpose();
  std::string guardian;
  EXPECT_TRUE(helmcal::testing::eventually(
      [&] {
        guardian = fs::exists(run_dir / "guardian.log") ? test_support::read_text(run_dir / "guardian.log") : "";
        return guardian.find("made safe") != std::string::npos;
      },
      20s))
      << guardian;
}

TEST_F(HilProcess, ASupplyTripIsAFaultReplyTheCoilsAtZeroAndExitOne) {
  row_file = "hil_supply_trip";
  rows = {"| supply_trip | `helmcal hil` serving, a field applied | over-current trip (status bit 0) before the next "
          "set | stopped safely: a `fault` reply naming the supply, the coils at zero, exit 1, every set in hil.csv | "
          "failed: the supply failed | a new session | "};
  ASSERT_NO_FATAL_FAILURE(start_hil());
  auto c = client("tripped");
  c->send({{"type", "set"}, {"id", "t-1"}, {"t_s", 0.0}, {"field_ut", {10.0, 10.0, 10.0}}});
  ASSERT_TRUE(c->reply_of("applied").has_value());
  control->trip_supply(0);  // over-current trip, status bit 0
  c->send({{"type", "set"}, {"id", "t-2"}, {"t_s", 0.1}, {"field_ut", {12.0, 10.0, 10.0}}});
  const auto e = c->reply_of("error");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->at("code"), "fault");
  EXPECT_EQ(e->at("id"), "t-2");
  EXPECT_EQ(hil->wait(30s).code, 1) << hil->output();
  EXPECT_TRUE(coils_at_zero_with_outputs_off(10s)) << control->supply_state().output_a.transpose();
  const std::string rows = test_support::read_text(run_dir / "hil.csv");
  EXPECT_NE(rows.find("\n1,t-1,"), std::string::npos) << rows;
  EXPECT_NE(rows.find("\n1,t-2,0.100000,"), std::string::npos) << rows;
  EXPECT_NE(rows.find(",fault,"), std::string::npos) << rows;
  const json summary = json::parse(test_support::read_text(run_dir / "hil.json"));
  EXPECT_EQ(summary.at("ended").get<std::string>().rfind("failed: ", 0), 0u) << summary.dump();
}

TEST_F(HilProcess, ASecondCommandIsRefusedWhileHilServesAndTheSessionGoesOn) {
  row_file = "second_command__hil";
  rows = {"| second_command | `helmcal hil` serving, a field applied | `helmcal field` and `helmcal run` on the same "
          "lab while `helmcal hil` serves | refused, exit 1, naming pid and command | serving, unaffected | - | "};
  ASSERT_NO_FATAL_FAILURE(start_hil());
  auto c = client("holder");
  c->send({{"type", "set"}, {"id", "h-1"}, {"t_s", 0.0}, {"field_ut", {5.0, -5.0, 10.0}}});
  ASSERT_TRUE(c->reply_of("applied").has_value());
  const Vec3 setpoint_a = control->supply_state().setpoint_a;
  std::ofstream(dir.path() / "procedure.yaml") << campaign_procedure_text({"refused", 3, 0.02, 2.0});
  const std::vector<std::vector<std::string>> seconds{
      {"field", "1", "2", "3", "--config", (dir.path() / "lab.yaml").string(), "--hold-s", "0"},
      {"run", (dir.path() / "procedure.yaml").string(), "--config", (dir.path() / "lab.yaml").string(), "--yes",
       "--out", (dir.path() / "refused-run").string()}};
  for (const auto& args : seconds) {
    std::vector<std::string> argv{HELMCAL_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    test_support::BackgroundProcess second(argv, dir.path(), dir.path() / (args[0] + "-refused.log"));
    const auto st = second.wait(60s);
    const std::string out = second.output();
    EXPECT_EQ(st.code, 1) << out;
    EXPECT_NE(out.find("in use"), std::string::npos) << out;
    EXPECT_NE(out.find("pid " + std::to_string(hil->pid())), std::string::npos) << out;
    EXPECT_NE(out.find("helmcal hil"), std::string::npos) << out;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "refused-run")) << "a refused command left its run folder";
  EXPECT_LT((control->supply_state().setpoint_a - setpoint_a).cwiseAbs().maxCoeff(), 1e-3) << "a refused command moved the coils";
  // The session goes on: the next set is applied.
  c->send({{"type", "set"}, {"id", "h-2"}, {"t_s", 0.1}, {"field_ut", {5.5, -5.0, 10.0}}});
  EXPECT_TRUE(c->reply_of("applied").has_value());
}

}  // namespace hil_process_test
