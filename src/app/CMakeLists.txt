# The commands (helmcal_commands, "app/..."): one file per subcommand. They open labs only through
# the lab session (src/session) and do not see the lab assembly (tests/layering). The executable
# is main() alone (app/entry.hpp: the command line lives in the library, compiled beside the others).
file(GLOB _app CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _app ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(helmcal_commands STATIC ${_app})
helmcal_expose(helmcal_commands app ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helmcal_commands PUBLIC helmcal_common helmcal_calibration helmcal_runfolder helmcal_hardware
  helmcal_live helmcal_sim helmcal_report helmcal_sequencer helmcal_orbit helmcal_session CLI11::CLI11 spdlog::spdlog)
add_executable(helmcal ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_compile_definitions(helmcal PRIVATE HELMCAL_VERSION="${PROJECT_VERSION}")
target_link_libraries(helmcal PRIVATE helmcal_commands)

# The executable finds its data in ../share/helmcal, relative to itself (src/session/lab_source.cpp).
# Installed that is <prefix>/share/helmcal; here the build tree stages links to the source
# folders at the same place relative to build/src/app/helmcal, so that one rule serves both.
set(HELMCAL_STAGED_SHARE ${CMAKE_CURRENT_BINARY_DIR}/../share/helmcal)
file(MAKE_DIRECTORY ${HELMCAL_STAGED_SHARE})
foreach(folder config procedures)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${HELMCAL_STAGED_SHARE}/${folder} SYMBOLIC)
endforeach()

# The man page, made from --help at build time (help2man calls the built executable).
find_program(HELP2MAN help2man REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/helmcal.1
  COMMAND ${HELP2MAN} --no-info --no-discard-stderr
          --name "calibrate a magnetometer in a Helmholtz coil system"
          --output ${CMAKE_CURRENT_BINARY_DIR}/helmcal.1 $<TARGET_FILE:helmcal>
  DEPENDS helmcal
  COMMENT "help2man: helmcal.1")
add_custom_target(helmcal_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/helmcal.1)
