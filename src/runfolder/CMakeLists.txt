# The run folder's files as typed structs: the sequencer writes them, the report reads them.
helmcal_module(helmcal_runfolder ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helmcal_runfolder PUBLIC helmcal_calibration nlohmann_json::nlohmann_json)
