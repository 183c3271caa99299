# Files people and flight software read: JSON, CSV, C header, SVG, HTML.
helmcal_module(helmcal_report ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_report helmcal_common helmcal_calibration helmcal_runfolder nlohmann_json::nlohmann_json)
