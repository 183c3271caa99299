# The run folder's files as typed structs: the sequencer writes them, the report reads them.
file(GLOB _runfolder CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(_runfolder)
  add_library(helmcal_runfolder STATIC ${_runfolder})
  set(_runfolder_scope PUBLIC)  # its own sources need the includes too
else()
  add_library(helmcal_runfolder INTERFACE)
  set(_runfolder_scope INTERFACE)
endif()
target_include_directories(helmcal_runfolder ${_runfolder_scope} ${HELMCAL_INCLUDE_DIRS})
target_link_libraries(helmcal_runfolder ${_runfolder_scope} helmcal_common helmcal_calibration nlohmann_json::nlohmann_json)
