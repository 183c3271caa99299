# The live view: an HTTP server (Boost.Beast on its own Asio thread) that shows a run as it
# happens and takes pause/resume/abort/confirm from the page with the run's token.
helmcal_module(helmcal_live ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_live helmcal_common helmcal_calibration helmcal_sequencer Boost::boost Threads::Threads
  nlohmann_json::nlohmann_json fmt::fmt)

# The page's three files, compiled in as raw strings so the binary serves them with no data
# folder. Editing one re-runs this step at the next build.
foreach(asset html css js)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page.${asset})
  string(TOUPPER ${asset} upper)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/page.${asset} HELMCAL_PAGE_${upper})
endforeach()
configure_file(page_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp @ONLY)
target_sources(helmcal_live PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
