# The drivers (helmcal_hardware, "hardware/..."), behind the interfaces in this folder, and the
# simulated lab (helmcal_sim, "hardware/sim/..."). The drivers do not see the simulator's headers.
file(GLOB _hw CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/modbus/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/serial/*.cpp)
add_library(helmcal_hardware STATIC ${_hw})
helmcal_expose(helmcal_hardware hardware ${CMAKE_CURRENT_SOURCE_DIR} EXCLUDE sim sim_avr assembly firmware CMakeLists.txt)
target_link_libraries(helmcal_hardware PUBLIC
  helmcal_common Eigen3::Eigen Boost::headers spdlog::spdlog yaml-cpp Threads::Threads
  PkgConfig::MODBUS PkgConfig::SERIALPORT)

# The simulated lab: the world model served over the real protocols, its control server and the
# client that turns its fixture and injects its faults. util: openpty.
file(GLOB _sim CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(helmcal_sim STATIC ${_sim})
helmcal_expose(helmcal_sim hardware/sim ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_link_libraries(helmcal_sim PUBLIC helmcal_hardware helmcal_calibration nlohmann_json::nlohmann_json util)

# A lab's instruments built from its config ("hardware/assembly/..."): the drivers, and the
# simulated operator when the config names a simulation control. A module of its own so that the
# commands cannot see it: they get their instruments from the lab session (src/session), which
# takes the lab lock and starts the guardian first (tests/layering proves it).
file(GLOB _assembly CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assembly/*.cpp)
add_library(helmcal_lab_assembly STATIC ${_assembly})
helmcal_expose(helmcal_lab_assembly hardware/assembly ${CMAKE_CURRENT_SOURCE_DIR}/assembly)
target_link_libraries(helmcal_lab_assembly PUBLIC helmcal_sim)

# The bridge firmware (hardware/firmware/hmc5883l_bridge), built for the ATmega328P with Debian's
# gcc-avr, avr-libc and arduino-core-avr: part of every build where they are installed
# (scripts/install-deps.sh), as scripts/firmware.sh builds it.
find_program(HELMCAL_AVR_GXX avr-g++)
set(_arduino_core /usr/share/arduino/hardware/arduino/avr/cores/arduino)
if(HELMCAL_AVR_GXX AND EXISTS ${_arduino_core})
  set(_fw ${CMAKE_CURRENT_SOURCE_DIR}/firmware/hmc5883l_bridge)
  set(HELMCAL_FIRMWARE_ELF ${CMAKE_BINARY_DIR}/firmware/hmc5883l_bridge.elf)
  add_custom_command(
    OUTPUT ${HELMCAL_FIRMWARE_ELF} ${CMAKE_BINARY_DIR}/firmware/hmc5883l_bridge.hex
    COMMAND make -s -C ${_fw} OUT=${CMAKE_BINARY_DIR}/firmware
    DEPENDS ${_fw}/hmc5883l_bridge.ino ${_fw}/Makefile
    COMMENT "Building the HMC5883L bridge firmware (ATmega328P)")
  add_custom_target(firmware ALL DEPENDS ${HELMCAL_FIRMWARE_ELF})
endif()

# That firmware run in simavr, with the chip model on its I2C bus (helmcal_sim_avr,
# "hardware/sim_avr/..."), and helmcal-avr-bridge, which serves it on a pty for bring-up by hand.
pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
if(SIMAVR_FOUND AND TARGET firmware)
  file(GLOB _sim_avr CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim_avr/*.cpp)
  add_library(helmcal_sim_avr STATIC ${_sim_avr})
  helmcal_expose(helmcal_sim_avr hardware/sim_avr ${CMAKE_CURRENT_SOURCE_DIR}/sim_avr)
  target_link_libraries(helmcal_sim_avr PUBLIC helmcal_sim PkgConfig::SIMAVR elf util fmt::fmt)
  target_compile_definitions(helmcal_sim_avr PRIVATE HELMCAL_FIRMWARE_ELF="${HELMCAL_FIRMWARE_ELF}")
  add_dependencies(helmcal_sim_avr firmware)
  add_executable(helmcal-avr-bridge ${CMAKE_CURRENT_SOURCE_DIR}/sim_avr/tool/avr_bridge_main.cpp)
  target_link_libraries(helmcal-avr-bridge PRIVATE helmcal_sim_avr)
  # The flush-and-read soak (scripts/flush-soak.sh, docs/reliability.md) on the simulated bridge
  # and on the firmware. pty_shim.cpp lets libserialport open a pty: its lstat, readlink and ioctl
  # must be in the program's dynamic symbol table to come before libc's (ENABLE_EXPORTS).
  add_executable(helmcal-flush-soak ${CMAKE_CURRENT_SOURCE_DIR}/sim_avr/tool/flush_soak_main.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/sim_avr/tool/pty_shim.cpp)
  target_link_libraries(helmcal-flush-soak PRIVATE helmcal_sim_avr ${CMAKE_DL_LIBS})
  set_target_properties(helmcal-flush-soak PROPERTIES ENABLE_EXPORTS ON)
endif()
