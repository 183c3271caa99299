#pragma once
// What `helmcal run` and `helmcal validate` check before any hardware is touched: the procedure
// (syntax, keys, types, order) and its physics against the lab config (currents within limits).
#include <optional>
#include <string>
#include <vector>

#include "hardware/lab_config.hpp"
#include "runfolder/sensors_file.hpp"
#include "sequencer/campaign_estimate.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::app {

struct RunInputs {
  sequencer::Procedure procedure;
  std::string config_path;    // the file read and opened
  std::string config_origin;  // set when config_path is a run folder's copy: the original it was copied from
  std::string config_text;
  hardware::LabConfig config;
  // The config as run.json names it: the original, also when the copy is what was read.
  const std::string& recorded_config_path() const { return config_origin.empty() ? config_path : config_origin; }
};

// Throws InputError naming file:line:column for the first problem found.
RunInputs load_and_validate(const std::string& procedure_path, const std::optional<std::string>& config_path);

// For `helmcal run --resume DIR`: the procedure and the config given, or else the run folder's
// copies (app/resume_inputs.hpp). Checked as load_and_validate checks them.
RunInputs load_and_validate_resume(const std::string& run_dir, const std::optional<std::string>& procedure_path,
                                   const std::optional<std::string>& config_path);

// The lab config given, or for a resume without one, the run folder's (app/resume_inputs.hpp);
// read and checked, with the simulated lab it would start. Fills the config_* fields of `in`.
// `command` ("run", "play") names the full form in a message about a missing copy.
void load_lab_inputs(RunInputs& in, const std::optional<std::string>& config_path, const std::string& resume_dir = "",
                     const std::string& command = "run");

sequencer::LabLimits lab_limits(const hardware::LabConfig& config);

// `play` and `hil` read the reference as the field at the centre all through, so on a lab whose
// monitor is the reference (monitor: use: reference) they run as on a lab without a monitor: the
// reference is not moved and no ambient change is recorded. Both the limits and the engine's lab.
sequencer::LabLimits lab_limits_reference_at_centre(const hardware::LabConfig& config);
void keep_reference_at_centre(sequencer::EngineLab& lab);

// The lab's figures the campaign-time estimate needs (supply slew, ramp step, polling, each
// link's request budget, the sensor's and the reference's rates).
sequencer::CampaignFigures campaign_figures(const hardware::LabConfig& config);
// What sensors.json says of each sensor: its type, mounting and place, and with the lab's coil
// geometry what the coils' field departs there from the centre's at the procedure's sweep field.
std::vector<runfolder::SensorEntry> sensor_placements(const hardware::LabConfig& config,
                                                      const sequencer::Procedure& procedure);
std::string coil_geometry_text(const hardware::LabConfig& config);

// "predicted 2 min 14 s (prompts excluded: 4)", for validate and run.
std::string predicted_text(const sequencer::Procedure& procedure, const hardware::LabConfig& config);

}  // namespace helmcal::app
