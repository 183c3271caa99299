#pragma once
// alignment.h for the flight software: how the satellite's magnetometers are rotated against each
// other (calibration/relative_alignment.hpp), as C99 constants and `static inline` functions.
//
// For each pair (a, b), with A and B the sensor names in upper case, a and b in lower case:
//   static const double HELMCAL_R_A_B[3][3]      R_ab = R_a^T R_b, row major: v_a = R_ab v_b
//   #define HELMCAL_R_A_B_ANGLE_DEG               its angle
//   #define HELMCAL_R_A_B_SIGMA_X_DEG (_Y_, _Z_)  1-sigma about a's x, y, z (absent when not known)
//   static inline void helmcal_rotate_a_b(const double in_b[3], double out_a[3])
// The axis and the residual between the two sensors' corrected vectors are in the comment.
// Everything the header defines starts with HELMCAL_ or helmcal_ and names both sensors, so it can
// be included beside each sensor's calibration.h (report/c_header.hpp, with its prefix).
#include <string>
#include <vector>

#include "calibration/relative_alignment.hpp"

namespace helmcal::report {

// `source`: where the alignment came from (run folder, file), for the comment. Throws
// std::invalid_argument when a sensor name is not a C identifier part (letters, digits, _).
std::string alignment_c_header(const std::vector<calibration::RelativeAlignment>& pairs,
                               const std::string& source);

}  // namespace helmcal::report
