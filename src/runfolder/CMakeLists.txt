# The run folder's files as typed structs: the sequencer writes them, the report reads them.
helmcal_module(helmcal_runfolder ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_runfolder helmcal_common helmcal_calibration nlohmann_json::nlohmann_json)
