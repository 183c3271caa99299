# Files people and flight software read: JSON, CSV, C header, SVG, HTML.
helmcal_module(helmcal_report ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helmcal_report PUBLIC helmcal_calibration nlohmann_json::nlohmann_json)
