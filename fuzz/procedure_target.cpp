// Fuzz target: the procedure loader (src/sequencer/procedure.hpp). Any text either loads into
// typed steps or is refused with an InputError; the physics check of a loaded procedure likewise.
#include <string>

#include "common/error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "sequencer/procedure.hpp"

HELMCAL_FUZZ_TARGET(procedure) {
  const std::string text(as_text(data, size));
  try {
    const sequencer::Procedure procedure = sequencer::parse_procedure(text, "fuzz.yaml");
    sequencer::LabLimits limits;
    limits.max_current_a = 2.0;
    limits.config_path = "fuzz-lab.yaml";
    sequencer::check_physics(procedure, limits);
  } catch (const InputError&) {
    // refused with a message: the expected outcome for most inputs
  } catch (const std::exception& e) {
    unexpected("procedure", e.what());
  }
  return 0;
}
