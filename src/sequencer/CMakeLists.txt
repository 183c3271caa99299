helmcal_module(helmcal_sequencer ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helmcal_sequencer PUBLIC helmcal_calibration helmcal_hardware helmcal_report helmcal_runfolder
  yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json)
