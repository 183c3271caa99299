cmake_minimum_required(VERSION 3.25)
project(helmcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HELMCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HELMCAL_BENCHMARKS "Build the Google Benchmark targets" ON)
option(HELMCAL_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Unity builds: each target's sources compiled as one translation unit, so Eigen, nlohmann/json,
# spdlog, Boost.Asio and GoogleTest are parsed and instantiated once per target instead of once per
# file (docs/architecture.md has the measurement). A name that two files of a target both define
# at file scope is then a compile error: that is what keeps this safe, so give such names a
# shared header or a name of their own. -DHELMCAL_UNITY_BUILD=OFF for one file at a time.
option(HELMCAL_UNITY_BUILD "Compile each target as one translation unit" ON)
if(HELMCAL_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
  # gcc warns when a class defined outside the main file has a member of a file-local type, a
  # real ODR risk in a header; in a unity build the "other file" is the one .cpp that defines
  # both, included once.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-subobject-linkage)
  endif()
endif()
# A static library's objects need not wait for the libraries it links (only its users' link does).
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# RelWithDebInfo keeps line tables and function names (-g1: every backtrace, sanitizer report and
# profile names file:line), not the variables' full debug information: -g cost 45 % more compile
# time for the helmcal target (docs/architecture.md, "The build"). -DHELMCAL_FULL_DEBUG_INFO=ON
# for a debugger that shows locals.
option(HELMCAL_FULL_DEBUG_INFO "RelWithDebInfo with full debug information (-g), not line tables only" OFF)
if(NOT HELMCAL_FULL_DEBUG_INFO)
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
endif()
if(HELMCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(HelmcalModules)
include(GNUInstallDirs)

# The test and fuzz helpers, as "tests/..." and "fuzz/..." (the fuzz targets are compiled into
# the reliability tests too).
add_library(helmcal_tests_root INTERFACE)
helmcal_expose(helmcal_tests_root tests ${PROJECT_SOURCE_DIR}/tests)
add_library(helmcal_fuzz_root INTERFACE)
helmcal_expose(helmcal_fuzz_root fuzz ${PROJECT_SOURCE_DIR}/fuzz)

# The modules, each after those it uses (docs/architecture.md draws the graph).
add_subdirectory(src/common)
add_subdirectory(src/calibration)
add_subdirectory(src/orbit)
add_subdirectory(src/playback)
add_subdirectory(src/runfolder)
add_subdirectory(hardware)
add_subdirectory(src/report)
add_subdirectory(src/sequencer)
add_subdirectory(src/live)
add_subdirectory(src/session)
add_subdirectory(src/app)

include(HelmcalInstall)

enable_testing()
add_subdirectory(tests)
if(HELMCAL_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(HELMCAL_FUZZ)
  add_subdirectory(fuzz)
endif()
