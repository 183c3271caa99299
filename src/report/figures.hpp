#pragma once
// The report's figures, each a standalone <svg> element (see svg_plot.hpp). Inputs are plain
// values so the figures can be drawn from a run folder or from values a test constructs.
#include <string>
#include <vector>

#include "calibration/result.hpp"
#include "report/point_errors.hpp"

namespace helmcal::report {

// Paper Fig. 2: normalised error delta = T - 1 of the uncalibrated data (constant) and of the data
// corrected during learning, min..max band and +-std, against the iteration.
std::string figure_learning(const std::vector<calibration::HistoryEntry>& history,
                            const calibration::ErrorStats& before, double field_ut,
                            const std::string& solver);

// Companion of Fig. 2 on a log scale, where the last iterations are visible: std of delta against
// the iteration, with the uncalibrated std and the expected noise floor.
std::string figure_learning_std(const std::vector<calibration::HistoryEntry>& history,
                                const calibration::ErrorStats& before, double field_ut,
                                double noise_floor_ut, const std::string& solver);

// Paper Figs. 3 and 4: equirectangular map of the error (uT) over the sphere, interpolated between
// the points (inverse distance on the sphere) and the points marked. `after` picks the calibrated
// error. The colour scale is symmetric about zero.
std::string figure_error_map(const std::vector<PointError>& points, bool after,
                             const std::string& id, const std::string& title);

// Histogram of the calibrated residual (uT) with the expected noise floor (+-1 sigma and the
// normal density of that sigma).
std::string figure_residual_histogram(const std::vector<PointError>& points, double noise_floor_ut);

// |heading error| (deg, log scale) against heading, for raw, offsets only and all constants.
std::string figure_heading_error(const std::vector<PointError>& points);

// Worst-case heading error: raw / offsets only / all constants, this run against the paper's
// (calibration/paper.hpp).
std::string figure_heading_worst_case(const HeadingWorstCase& worst);

}  // namespace helmcal::report
