# The drivers (helmcal_hardware, "hardware/..."), behind the interfaces in this folder, and the
# simulated lab (helmcal_sim, "hardware/sim/..."). The drivers do not see the simulator's headers.
file(GLOB _hw CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/modbus/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/serial/*.cpp)
add_library(helmcal_hardware STATIC ${_hw})
helmcal_expose(helmcal_hardware hardware ${CMAKE_CURRENT_SOURCE_DIR} EXCLUDE sim firmware CMakeLists.txt)
target_link_libraries(helmcal_hardware PUBLIC
  helmcal_common Eigen3::Eigen Boost::headers spdlog::spdlog yaml-cpp Threads::Threads
  PkgConfig::MODBUS PkgConfig::SERIALPORT)

# The simulated lab: the world model served over the real protocols, its control server and the
# client that turns its fixture and injects its faults. util: openpty.
file(GLOB _sim CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(helmcal_sim STATIC ${_sim})
helmcal_expose(helmcal_sim hardware/sim ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_link_libraries(helmcal_sim PUBLIC helmcal_hardware helmcal_calibration nlohmann_json::nlohmann_json util)
