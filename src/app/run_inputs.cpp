#include "app/run_inputs.hpp"

#include "app/lab_session.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/run_folder.hpp"

namespace helmcal::app {

sequencer::LabLimits lab_limits(const hardware::LabConfig& config) {
  sequencer::LabLimits l;
  l.matrix_ut_per_a = config.coils.matrix_ut_per_a;
  l.earth_field_max_ut = config.coils.earth_field_max_ut;
  l.max_current_a = config.supply.limits.max_current_a;
  l.max_slew_a_per_s = config.supply.limits.max_slew_a_per_s;
  l.config_path = config.source_path.empty() ? "the lab config" : config.source_path;
  return l;
}

RunInputs load_and_validate(const std::string& procedure_path, const std::optional<std::string>& config_path) {
  RunInputs in;
  in.procedure = sequencer::load_procedure(procedure_path);
  in.config_path = config_path ? *config_path : default_lab_config_path();
  in.config_text = sequencer::read_text_file(in.config_path, "lab config");
  in.config = hardware::load_lab_config(in.config_path);
  // The simulated lab this process would start (LabSession) is input too, checked before the
  // run folder exists.
  if (in.config.simulation && in.config.simulation.IsMap() && !in.config.simulation_control) {
    sim::check_simulated_lab(in.config);
  }
  sequencer::check_physics(in.procedure, lab_limits(in.config));
  return in;
}

}  // namespace helmcal::app
