#pragma once
// calibration.h for the flight software: the constants and a C99 `static inline` function that
// applies the inverse model (eq. 2.1) to a raw vector.
#include <string>

#include "calibration/constants.hpp"
#include "calibration/result.hpp"

namespace helmcal::report {

struct CHeaderInfo {
  std::string satellite;  // for the comment block only; may be empty
  std::string sensor;
  std::string source;     // where the constants came from (run folder, file)
  // The sensor's name (a C identifier, e.g. "adcs"), so that several sensors' headers can be
  // included in one translation unit: every identifier the header defines gets it, lower case in
  // functions and constants (helmcal_adcs_correct_ut), upper case in macros (HELMCAL_ADCS_FIELD_UT,
  // the include guard too). Empty: the one-sensor names (helmcal_correct_ut, HELMCAL_FIELD_UT).
  std::string prefix;
};

// The header text. Throws std::invalid_argument when info.prefix has a character no C identifier
// has. Input and output of helmcal_correct_ut() are in uT, the unit of the sensor's
// reading after its gain (LSB / (LSB/Gauss) * 100); the function divides by HELMCAL_FIELD_UT, applies
// the model in the paper's normalised units and multiplies back. helmcal_correct_normalised() takes
// and returns normalised units, for code that normalises itself.
// With `vector` (the vector method ran), the header also carries that fit's own constants and
// its rotation R (sensor -> fixture), and helmcal_apply_vector(raw_ut, fixture_ut) computes
// b_fixture_ut = R . (F . inverse_model(raw_ut / F)), as `helmcal apply --method vector` does.
std::string c_header(const calibration::Constants& constants, double field_ut,
                     const CHeaderInfo& info = {},
                     const calibration::VectorReport* vector = nullptr);

}  // namespace helmcal::report
