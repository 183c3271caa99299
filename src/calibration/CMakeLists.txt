# Pure maths: Eigen only. No I/O, no clocks, no hardware or sequencer headers.
helmcal_module(helmcal_calibration ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helmcal_calibration PUBLIC Eigen3::Eigen)
