#pragma once
// `helmcal hil` as a process against the simulated lab served by another (`helmcal simulate`), for
// the tests that drive it through the protocol (hil_process_test.cpp, hil_bdot_test.cpp).
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "tests/reliability/hil_line_client.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::reliability {

using namespace std::chrono_literals;

// The simulated lab with the guardian asked for (`supply.guardian: always`, as a supply without a
// device watchdog gets it), served by its own process; `helmcal hil` started on it by start_hil().
class HilProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("HELMCAL_RUNTIME_DIR", (dir.path() / "locks").c_str(), 1);  // this test's own locks
    YAML::Node doc = sim_config();
    doc["supply"]["guardian"] = "always";  // as a supply without a device watchdog gets it
    write_yaml(dir.path() / "sim.yaml", doc);
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
  }
  void TearDown() override {
    if (!rows.empty()) {  // this case's rows of the fault matrix (scripts/fault-matrix.sh)
      std::filesystem::create_directories("fault_matrix");
      std::ofstream out("fault_matrix/" + row_file + ".md");
      for (const std::string& row : rows) out << row << (HasFailure() ? "FAIL" : "pass") << " |\n";
    }
    if (hil && !hil->exited()) {
      hil->signal(SIGTERM);
      hil->wait(20s);
    }
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
    ::unsetenv("HELMCAL_RUNTIME_DIR");
  }

  // The lab the simulator serves (before the guardian is asked for): the default simulated one.
  virtual YAML::Node sim_config() { return fast_sim_config("simulated.yaml", "simulated-supply.yaml"); }

  // `helmcal hil` on the lab, once it serves (the Earth-field estimate done); `extra`: more options.
  void start_hil(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{HELMCAL_BINARY, "hil", "--config", (dir.path() / "lab.yaml").string(), "--listen",
                                  "127.0.0.1:0", "--yes", "--out", run_dir.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    hil = std::make_unique<test_support::BackgroundProcess>(args, dir.path(), dir.path() / "hil.log");
    ASSERT_TRUE(hil->wait_for_output("helmcal hil: serving on", 120s)) << hil->output();
    const auto at = hil_endpoint_in(hil->output());
    ASSERT_TRUE(at.has_value()) << hil->output();
    endpoint = *at;
  }

  // A client past its hello.
  // A client that says it updates at `rate_hz`: the server's slew check allows one period of it
  // per set (an undeclared rate gets the budget's period, hundreds of a second on this lab).
  std::unique_ptr<HilLineClient> client(const std::string& name, double rate_hz = 10.0) {
    auto c = std::make_unique<HilLineClient>(endpoint);
    EXPECT_TRUE(c->connected());
    c->send(nlohmann::json{{"type", "hello"}, {"token", endpoint.token}, {"client", name}, {"rate_hz", rate_hz}});
    const auto hello = c->reply_of("hello");
    EXPECT_TRUE(hello.has_value()) << "no hello reply";
    if (hello) {
      EXPECT_GT(hello->at("budget_hz").get<double>(), 0.0);
    }
    return c;
  }

  bool coils_at_zero_with_outputs_off(std::chrono::milliseconds within) {
    return helmcal::testing::eventually(
        [&] {
          const sim::SimSupplyState s = control->supply_state();
          return !s.outputs_on && s.output_a.cwiseAbs().maxCoeff() < 1e-3;
        },
        within);
  }

  test_support::TempDir dir{"hil-process"};
  std::filesystem::path run_dir = dir.path() / "hil-run";
  std::unique_ptr<test_support::BackgroundProcess> simulator;
  std::unique_ptr<test_support::BackgroundProcess> hil;
  std::unique_ptr<sim::SimControlClient> control;
  HilEndpoint endpoint;
  // The fault-matrix rows this case stands for, each without its result (TearDown adds it).
  std::string row_file;
  std::vector<std::string> rows;
};

}  // namespace helmcal::reliability
