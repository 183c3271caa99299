// Every subcommand of the binary, by what it does to a lab, so that the next command cannot forget
// the lab lock or the guardian. The list of subcommands is the binary's own (`helmcal --help`):
// one that is not classified here fails the first test until it is. Then, through the real
// binary against a simulated lab served by another process:
// - every command that opens the lab is refused (exit 1, naming the holder) while another holds
//   it: it went through the lab session, which takes the lock before any instrument is built;
// - on a supply that asks for a guardian (`supply.guardian: always`), every command that can
//   write a setpoint starts one, and the commands that only read start none.
// The hidden `helmcal guard` is the one command that opens a lab outside a session: it is the
// guardian, and holds the lock its dead parent took (src/session/coils_made_safe.hpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "hardware/lab_config.hpp"
#include "hardware/lab_lock.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "support/shell.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/simulator_process.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
using namespace helmcal::test_support;
namespace fs = std::filesystem;

enum class LabUse {
  none,               // touches no lab (or, simulate, is one)
  reads_instruments,  // session::InstrumentSession: the lock, no way to write a setpoint
  drives_coils,       // session::CoilSession: the lock and, where the supply needs one, the guardian
};

const std::map<std::string, LabUse>& registry() {
  static const std::map<std::string, LabUse> r{
      {"run", LabUse::drives_coils},      {"play", LabUse::drives_coils},   {"field", LabUse::drives_coils},
      {"check", LabUse::reads_instruments}, {"read", LabUse::reads_instruments},
      {"identify", LabUse::reads_instruments}, {"relays", LabUse::reads_instruments},
      {"validate", LabUse::none},         {"calibrate", LabUse::none},      {"apply", LabUse::none},
      {"report", LabUse::none},           {"simulate", LabUse::none},       {"serve", LabUse::none},
      {"ports", LabUse::none},            {"orbit", LabUse::none},          {"hil", LabUse::drives_coils},
  };
  return r;
}

// The subcommands `helmcal --help` lists: the lines of its "Subcommands:" part that start with
// two spaces and a name.
std::set<std::string> listed_subcommands() {
  test_support::RunResult shell;
  const std::string help = (shell = test_support::run_shell(std::string(HELMCAL_BINARY) + " --help")).output;
  EXPECT_EQ(shell.exit_code, 0) << help;
  std::set<std::string> names;
  const auto at = help.find("Subcommands:");
  EXPECT_NE(at, std::string::npos) << help;
  if (at == std::string::npos) return names;
  std::istringstream in(help.substr(at));
  std::string line;
  std::getline(in, line);
  const std::regex entry(R"(^  ([a-z][a-z0-9-]*)\s)");
  for (std::smatch m; std::getline(in, line);) {
    if (std::regex_search(line, m, entry)) names.insert(m[1]);
  }
  return names;
}

TEST(LabSessionRegistry, EverySubcommandOfTheBinaryIsClassified) {
  const std::set<std::string> listed = listed_subcommands();
  ASSERT_GE(listed.size(), 10u) << "the help's format changed: fix listed_subcommands()";
  for (const auto& name : listed) {
    EXPECT_TRUE(registry().count(name))
        << "`helmcal " << name << "` is not classified: add it to registry() in this file, and if it can write a "
        << "setpoint, open its lab with session::CoilSession (src/session/lab_session.hpp)";
  }
  for (const auto& [name, use] : registry()) EXPECT_TRUE(listed.count(name)) << name << " is no longer a subcommand";
}

class LabCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("HELMCAL_RUNTIME_DIR", (dir.path() / "locks").c_str(), 1);  // this test's own locks
    YAML::Node doc = fast_sim_config("simulated.yaml", "simulated-supply.yaml");
    doc["supply"]["guardian"] = "always";  // as a supply without a device watchdog gets it
    write_yaml(dir.path() / "sim.yaml", doc);
    std::ofstream(dir.path() / "procedure.yaml") << campaign_procedure_text({"registry", 2, 0.01, 2.0});
    std::ofstream(dir.path() / "profile.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n0.3,10,0,0\n0.6,0,-10,5\n";
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
    config = hardware::load_lab_config((dir.path() / "lab.yaml").string());
    ASSERT_TRUE(hardware::needs_guardian(config.supply)) << "the written lab config lost supply.guardian";
  }
  void TearDown() override {
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
    ::unsetenv("HELMCAL_RUNTIME_DIR");
  }

  // An invocation of each command that opens the lab, complete and quick on this lab.
  std::vector<std::string> invocation(const std::string& command, int n) const {
    const std::string lab = (dir.path() / "lab.yaml").string();
    const std::string out = (dir.path() / (command + "-" + std::to_string(n))).string();
    if (command == "run") return {"run", (dir.path() / "procedure.yaml").string(), "--config", lab, "--yes", "--out", out};
    if (command == "play") return {"play", (dir.path() / "profile.csv").string(), "--config", lab, "--yes", "--out", out};
    // No client comes: it serves for no time after the Earth-field estimate, and ends.
    if (command == "hil") return {"hil", "--config", lab, "--yes", "--listen", "127.0.0.1:0", "--wait-s", "0", "--out", out};
    if (command == "field") return {"field", "1", "2", "3", "--config", lab, "--hold-s", "0"};
    if (command == "check") return {"check", "--config", lab, "--samples", "2"};
    if (command == "read") return {"read", "sensor", "--config", lab, "--count", "2"};
    if (command == "identify") return {"identify", "--config", lab};
    if (command == "relays") return {"relays", "--config", lab};
    ADD_FAILURE() << "no invocation for `helmcal " << command << "`: add one to invocation()";
    return {};
  }

  RunResult run(const std::vector<std::string>& args) {
    std::vector<std::string> argv{HELMCAL_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    BackgroundProcess child(argv, dir.path(), dir.path() / ("cmd-" + std::to_string(++runs) + ".log"));
    RunResult r;
    r.status = child.wait(180s);
    r.timed_out = child.timed_out();
    r.output = child.output();
    return r;
  }

  TempDir dir{"lab-registry"};
  std::unique_ptr<BackgroundProcess> simulator;
  std::unique_ptr<sim::SimControlClient> control;
  hardware::LabConfig config;
  int runs = 0;
};

TEST_F(LabCommands, EveryCommandThatOpensTheLabIsRefusedWhileAnotherHoldsIt) {
  hardware::LockHolder holder;
  holder.pid = static_cast<long>(::getpid());
  holder.command = "registry-holder";
  holder.run_folder = "runs/held-by-the-test";
  const hardware::LabLock held(hardware::lab_endpoints(config), holder, hardware::lock_runtime_dir());
  int opened = 0;
  for (const auto& [command, use] : registry()) {
    if (use == LabUse::none) continue;
    ++opened;
    const RunResult r = run(invocation(command, 1));
    EXPECT_EQ(r.status.code, 1) << command << ":\n" << r.output;
    EXPECT_NE(r.output.find("pid " + std::to_string(::getpid()) + " (helmcal registry-holder"), std::string::npos)
        << command << " did not name the holder:\n" << r.output;
    EXPECT_NE(r.output.find("runs/held-by-the-test"), std::string::npos) << command << ":\n" << r.output;
    EXPECT_EQ(r.output.find("guardian started"), std::string::npos) << command << ":\n" << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / (command + "-1"))) << command << " left a run folder behind";
  }
  EXPECT_EQ(opened, 8);
  EXPECT_FALSE(control->supply_state().outputs_on) << "a refused command turned the outputs on";
}

TEST_F(LabCommands, EveryCommandThatCanWriteASetpointStartsTheGuardianAndOnlyThose) {
  for (const auto& [command, use] : registry()) {
    if (use == LabUse::none) continue;
    const RunResult r = run(invocation(command, 2));
    EXPECT_EQ(r.status.code, 0) << command << ":\n" << r.output;
    const bool guarded = r.output.find("guardian started") != std::string::npos;
    EXPECT_EQ(guarded, use == LabUse::drives_coils) << command << ":\n" << r.output;
    const sim::SimSupplyState s = control->supply_state();
    EXPECT_FALSE(s.outputs_on) << command << " left the outputs on";
    EXPECT_LT(s.output_a.cwiseAbs().maxCoeff(), 1e-3) << command << ": " << s.output_a.transpose();
  }
}

}  // namespace
