# Runs a procedure on a lab's instruments and writes the run folder.
helmcal_module(helmcal_sequencer ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_sequencer helmcal_common helmcal_calibration helmcal_runfolder helmcal_hardware
  helmcal_playback yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json)
