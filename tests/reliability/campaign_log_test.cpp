// One logger per run, as `helmcal run` makes it (sequencer/campaign_log.hpp): the Modbus driver's
// retries, under injected faults, land in the run folder's campaign.log beside the engine's own
// lines, and reach the live view's observer too.
#include <gtest/gtest.h>

#include <mutex>
#include <vector>

#include "hardware/assembly/lab_with_operator.hpp"
#include "sequencer/campaign_log.hpp"
#include "sequencer/interrupts.hpp"
#include "tests/reliability/campaign_rig.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
namespace fs = std::filesystem;

class LogLines : public sequencer::RunObserver {
 public:
  void on_log(const std::string& level, const std::string& line) override {
    std::lock_guard lock(mutex_);
    lines_.push_back(level + ": " + line);
  }
  std::vector<std::string> lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

TEST(CampaignLog, DriverRetriesUnderInjectedFaultsAreInCampaignLog) {
  const sequencer::Procedure procedure = sequencer::parse_procedure(campaign_procedure_text(), "campaign-log.yaml");
  sim::SimulatedLab lab(fast_simulated_config());
  lab.start();
  hardware::LabConfig driven = lab.lab_config();
  make_driver_config_fast(driven);
  // Busy replies are retried at once after a short backoff; eight retries ride out any burst.
  driven.supply.link.retries = 8;
  driven.supply.link.reconnect_backoff = std::chrono::milliseconds(1);
  driven.supply.link.reconnect_backoff_max = std::chrono::milliseconds(4);
  TempDir run_dir("campaign-log");

  LogLines observer;
  sequencer::RunSummary summary;
  {
    const auto log = sequencer::make_campaign_logger(run_dir.path().string(), false, &observer);
    hardware::Lab drivers = sim::make_lab_with_operator(driven, log);
    sequencer::Interrupts irq;
    FakeOperator op;
    sequencer::EngineOptions o = test_support::engine_options(run_dir.path().string(), op, irq);
    o.config_text = "campaign-log lab";
    o.config_path = "campaign-log-lab.yaml";
    o.observer = &observer;
    o.log = log;
    sequencer::EngineLab engine_lab{drivers.supply.get(), &drivers.sensor(), drivers.reference.get(),
                                    drivers.fixture.get(), driven.coils.matrix_ut_per_a,
                                    driven.coils.earth_field_max_ut, {}};
    sim::ModbusFaults busy;
    busy.exception_probability = 0.1;
    busy.exception_code = 6;
    busy.seed = 17;
    lab.set_modbus_faults(busy);
    summary = sequencer::Engine(procedure, engine_lab, o).run();
    lab.set_modbus_faults({});
  }
  EXPECT_EQ(summary.outcome, sequencer::RunState::done) << summary.reason;

  const std::string text = read_text(run_dir.path() / "campaign.log");
  const std::string retry = "failed (Slave device or server is busy); retrying";
  const auto at = text.find(retry);
  ASSERT_NE(at, std::string::npos) << "no driver retry in campaign.log:\n" << text;
  // The driver's line in the run's format, among the engine's own.
  const std::string line = text.substr(text.rfind('\n', at) + 1, text.find('\n', at) - text.rfind('\n', at) - 1);
  EXPECT_NE(line.find("] [campaign] [warning] "), std::string::npos) << line;
  EXPECT_NE(text.find(" -> done"), std::string::npos) << text;

  bool observed = false;
  for (const auto& l : observer.lines()) observed = observed || (l.rfind("warning: ", 0) == 0 && l.find(retry) != std::string::npos);
  EXPECT_TRUE(observed) << "the live view's observer did not get the driver's retry";
}

}  // namespace
