# Foundations every other module may use: errors and exit codes, YAML and CSV readers, durable
# files, the clock, signal handling, the version. Depends on no other helmcal module.
file(GLOB _common CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(helmcal_common STATIC ${_common})
target_include_directories(helmcal_common PUBLIC ${HELMCAL_INCLUDE_DIRS})
target_link_libraries(helmcal_common PUBLIC yaml-cpp fmt::fmt Threads::Threads)
