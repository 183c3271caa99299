# Files people and flight software read: JSON, CSV, C header, SVG, HTML.
helmcal_module(helmcal_report ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_report helmcal_common helmcal_calibration helmcal_runfolder nlohmann_json::nlohmann_json)

# report.html's style sheet is report.css, compiled in as a raw string so the page stays one
# self-contained file. Editing report.css re-runs this step at the next build.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report.css)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report.css HELMCAL_REPORT_CSS)
configure_file(report_css.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/report_css.cpp @ONLY)
target_sources(helmcal_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/report_css.cpp)
