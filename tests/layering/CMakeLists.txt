# The module isolation of cmake/HelmcalModules.cmake, proved: each probe is one source file that
# links a module and includes a header of a module that module does not use. Building it must
# fail on that include (the pass expression names the header, so a probe failing for another
# reason fails the test too). The probes are not part of `all`; ctest builds each one.
set(HELMCAL_LAYERING_PROBES
  "common_sees_no_calibration|helmcal_common|calibration/constants.hpp"
  "calibration_sees_no_hardware|helmcal_calibration|hardware/coil_supply.hpp"
  "runfolder_sees_no_report|helmcal_runfolder|report/run_report.hpp"
  "drivers_see_no_simulator|helmcal_hardware|hardware/sim/world.hpp"
  "drivers_see_no_avr_emulation|helmcal_hardware|hardware/sim_avr/emulated_bridge.hpp"
  "report_sees_no_sequencer|helmcal_report|sequencer/engine.hpp"
  "report_sees_no_hardware|helmcal_report|hardware/coil_supply.hpp"
  "sequencer_sees_no_simulator|helmcal_sequencer|hardware/sim/simulated_lab.hpp"
  "sequencer_sees_no_report|helmcal_sequencer|report/run_report.hpp"
  "orbit_sees_no_hardware|helmcal_orbit|hardware/coil_supply.hpp"
  "playback_sees_no_hardware|helmcal_playback|hardware/coil_supply.hpp"
  "sequencer_sees_no_app|helmcal_sequencer|app/commands.hpp"
  "sequencer_sees_no_lab_session|helmcal_sequencer|session/lab_session.hpp"
  "sequencer_sees_no_live_view|helmcal_sequencer|live/live_server.hpp"
  "live_view_sees_no_simulator|helmcal_live|hardware/sim/simulated_lab.hpp"
  "commands_see_no_lab_assembly|helmcal_commands|hardware/assembly/lab.hpp"
  "commands_see_no_simulated_operator|helmcal_commands|hardware/assembly/lab_with_operator.hpp")
foreach(probe IN LISTS HELMCAL_LAYERING_PROBES)
  string(REPLACE "|" ";" fields "${probe}")
  list(GET fields 0 name)
  list(GET fields 1 module)
  list(GET fields 2 header)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
  file(WRITE ${source} "// ${module} must not see ${header}\n#include \"${header}\"\n")
  add_library(layering_${name} OBJECT EXCLUDE_FROM_ALL ${source})
  target_link_libraries(layering_${name} PRIVATE ${module})
  add_test(NAME layering.${name}
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_${name})
  string(REPLACE "." "\\." header_regex "${header}")
  # gcc says "H: No such file or directory", clang "'H' file not found" (the sanitizer build is
  # clang's); either names the header, so a probe failing for any other reason still fails.
  set_tests_properties(layering.${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${header_regex}: No such file or directory;'${header_regex}' file not found"
    TIMEOUT 120)
endforeach()
