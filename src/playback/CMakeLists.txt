# Field playback, the pure part: the profile CSV and its check against the supply before anything
# moves. Like calibration: common, calibration and Eigen only; no hardware, no clocks.
helmcal_module(helmcal_playback ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_playback helmcal_common helmcal_calibration Eigen3::Eigen)
