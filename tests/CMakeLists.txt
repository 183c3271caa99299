find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder, so a module's tests build alone: test_calibration, ... A test
# executable sees the headers of the libraries it links (cmake/HelmcalModules.cmake), the test
# helpers as "tests/<folder>/..." (or, older style, "<folder>/..." from tests/), and the test data
# through HELMCAL_SOURCE_DIR.
function(helmcal_tests name dir)
  file(GLOB _tests CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT _tests)
    return()
  endif()
  add_executable(${name} ${_tests})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} helmcal_tests_root GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HELMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(DEFINED ${name}_SERIAL)
    # Tests whose figures CPU load biases (${name}_SERIAL, a gtest filter) run alone, after the
    # others: ctest's RUN_SERIAL.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${${name}_SERIAL}" PROPERTIES TIMEOUT 300)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${${name}_SERIAL}"
      PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

# Only the tests that run the helmcal executable need it built: they get its path as
# HELMCAL_BINARY. The other folders build and run without the app.
function(helmcal_tests_run_the_app name)
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE HELMCAL_BINARY="$<TARGET_FILE:helmcal>")
    add_dependencies(${name} helmcal)
  endif()
endfunction()


helmcal_tests(test_common ${CMAKE_CURRENT_SOURCE_DIR}/common helmcal_common)
helmcal_tests(test_calibration ${CMAKE_CURRENT_SOURCE_DIR}/calibration helmcal_calibration)
helmcal_tests(test_orbit ${CMAKE_CURRENT_SOURCE_DIR}/orbit helmcal_orbit)
helmcal_tests(test_playback ${CMAKE_CURRENT_SOURCE_DIR}/playback helmcal_playback helmcal_orbit)
helmcal_tests(test_hardware ${CMAKE_CURRENT_SOURCE_DIR}/hardware helmcal_lab_assembly)
helmcal_tests(test_sequencer ${CMAKE_CURRENT_SOURCE_DIR}/sequencer helmcal_sequencer helmcal_sim)
helmcal_tests(test_report ${CMAKE_CURRENT_SOURCE_DIR}/report helmcal_report)
helmcal_tests(test_runfolder ${CMAKE_CURRENT_SOURCE_DIR}/runfolder helmcal_runfolder helmcal_report helmcal_sequencer)
# The paper's campaign judges the e/3 bias that four orientations leave to 4 of its own sigma (0.3 %
# of the bias): under the load of the process tests running beside it (CI, ctest -j6) the samples
# taken right after each ramp shift it by 4-5 sigma (seen once in CI: -0.013 +- 0.0027; -0.003 to
# -0.005 alone), the systematic docs/reliability.md names under known gaps. It runs alone.
set(test_integration_SERIAL "Campaign.PaperCampaignRecoversTableIAndTheEarthFieldAndShowsTheResidual")
helmcal_tests(test_integration ${CMAKE_CURRENT_SOURCE_DIR}/integration helmcal_sequencer helmcal_lab_assembly helmcal_report)
helmcal_tests(test_reliability ${CMAKE_CURRENT_SOURCE_DIR}/reliability helmcal_sequencer helmcal_lab_assembly helmcal_report helmcal_session
  helmcal_fuzz_root)
helmcal_tests(test_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli helmcal_sequencer helmcal_lab_assembly helmcal_report)
# The bridge firmware in simavr (hardware/sim_avr): where the AVR packages are installed.
if(TARGET helmcal_sim_avr)
  helmcal_tests(test_firmware ${CMAKE_CURRENT_SOURCE_DIR}/firmware helmcal_sim_avr nlohmann_json::nlohmann_json)
  target_compile_definitions(test_firmware PRIVATE HELMCAL_AVR_BRIDGE="$<TARGET_FILE:helmcal-avr-bridge>")
  add_dependencies(test_firmware helmcal-avr-bridge)
  helmcal_tests_run_the_app(test_firmware)
endif()
helmcal_tests(test_live ${CMAKE_CURRENT_SOURCE_DIR}/live helmcal_live helmcal_sim)
helmcal_tests_run_the_app(test_live)
helmcal_tests_run_the_app(test_reliability)
helmcal_tests_run_the_app(test_cli)

# The report test decodes the browser's screenshot of report.html (libpng, from install-deps).
find_package(PNG REQUIRED)
if(TARGET test_report)
  target_link_libraries(test_report PRIVATE PNG::PNG)
endif()
# So does the live page's browser test (tests/live/live_browser_test.cpp).
if(TARGET test_live)
  target_link_libraries(test_live PRIVATE PNG::PNG)
endif()

add_subdirectory(layering)
add_subdirectory(package)

# The client process of ModbusFaults.WatchdogTurnsOutputsOffWhenTheClientIsKilled, which SIGKILLs
# it: a program of its own, so that no helper shows up in ctest as a skipped test.
add_executable(modbus_watchdog_child ${CMAKE_CURRENT_SOURCE_DIR}/hardware/helpers/modbus_watchdog_child.cpp)
target_link_libraries(modbus_watchdog_child PRIVATE helmcal_hardware)
if(TARGET test_hardware)
  add_dependencies(test_hardware modbus_watchdog_child)
  target_compile_definitions(test_hardware PRIVATE HELMCAL_WATCHDOG_CHILD="$<TARGET_FILE:modbus_watchdog_child>")
endif()
