find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${_benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # The calibration core is pure maths: its bench links only that, so it builds (fast) even
  # while the hardware and sequencer libraries are being changed.
  if(name STREQUAL "calibration_bench")
    target_link_libraries(${name} PRIVATE helmcal_calibration benchmark::benchmark)
  elseif(name STREQUAL "live_bench")
    # It reuses the live tests' plain-socket SSE client (tests/live/http_client.hpp).
    target_link_libraries(${name} PRIVATE helmcal_live benchmark::benchmark)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  elseif(name STREQUAL "orbit_bench")
    target_link_libraries(${name} PRIVATE helmcal_orbit benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE helmcal_sequencer helmcal_lab_assembly benchmark::benchmark)
  endif()
endforeach()
