#pragma once
// What `helmcal run` and `helmcal validate` check before any hardware is touched: the procedure
// (syntax, keys, types, order) and its physics against the lab config (currents within limits).
#include <optional>
#include <string>

#include "hardware/lab_config.hpp"
#include "sequencer/campaign_estimate.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::app {

struct RunInputs {
  sequencer::Procedure procedure;
  std::string config_path;
  std::string config_text;
  hardware::LabConfig config;
};

// Throws InputError naming file:line:column for the first problem found.
RunInputs load_and_validate(const std::string& procedure_path, const std::optional<std::string>& config_path);

sequencer::LabLimits lab_limits(const hardware::LabConfig& config);

// The lab's figures the campaign-time estimate needs (supply slew, ramp step, polling, each
// link's request budget, the sensor's and the reference's rates).
sequencer::CampaignFigures campaign_figures(const hardware::LabConfig& config);

// "predicted 2 min 14 s (prompts excluded: 4)", for validate and run.
std::string predicted_text(const sequencer::Procedure& procedure, const hardware::LabConfig& config);

}  // namespace helmcal::app
