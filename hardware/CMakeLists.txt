# Drivers and the simulated lab, behind the interfaces in this folder.
file(GLOB _hw CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/modbus/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/serial/*.cpp)
add_library(helmcal_hardware STATIC ${_hw})
target_include_directories(helmcal_hardware PUBLIC ${HELMCAL_INCLUDE_DIRS})
target_link_libraries(helmcal_hardware PUBLIC
  helmcal_common Eigen3::Eigen Boost::headers spdlog::spdlog yaml-cpp Threads::Threads
  PkgConfig::MODBUS PkgConfig::SERIALPORT)

# The simulated lab: the world model served over the real protocols.
file(GLOB _sim CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(helmcal_sim STATIC ${_sim})
target_include_directories(helmcal_sim PUBLIC ${HELMCAL_INCLUDE_DIRS})
target_link_libraries(helmcal_sim PUBLIC helmcal_hardware helmcal_calibration util)
