file(GLOB _app CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(helmcal ${_app})
target_include_directories(helmcal PRIVATE ${HELMCAL_INCLUDE_DIRS})
target_compile_definitions(helmcal PRIVATE HELMCAL_VERSION="${PROJECT_VERSION}"
  HELMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(helmcal PRIVATE helmcal_sequencer helmcal_sim helmcal_report CLI11::CLI11)
