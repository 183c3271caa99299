# Pure maths: Eigen only. No I/O, no clocks, no hardware or sequencer headers.
helmcal_module(helmcal_calibration ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_calibration helmcal_common Eigen3::Eigen)
