#pragma once
// `helmcal apply`: the inverse model applied to every row of a CSV of sensor readings.
#include <istream>
#include <string>

#include <Eigen/Core>

#include "calibration/constants.hpp"

namespace helmcal::report {

// Reads a CSV with a header row (lines starting with '#' are comments, kept in the output) and
// columns x, y, z in uT in any order among others. Returns the same text with four columns added
// to every row: x_corrected, y_corrected, z_corrected (uT) and magnitude (uT, of the corrected
// vector). Fields are split at commas; quoting is not supported.
// Throws InputError "<source>:<line>: ..." for a missing column, a bad number, a row with the wrong
// number of fields, or no data rows. Non-finite readings ("nan") give "nan" corrected values.
// With rotation (the vector method's R, sensor -> fixture), the corrected columns are
// R . correct(raw): the field in the fixture frame.
std::string apply_calibration_csv(const calibration::Constants& constants, double field_ut,
                                  std::istream& csv, const std::string& source_name,
                                  const std::string& calibration_name,
                                  const Eigen::Matrix3d* rotation = nullptr);

}  // namespace helmcal::report
