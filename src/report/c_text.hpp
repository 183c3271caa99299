#pragma once
// Text for the C headers the flight software includes (calibration.h, alignment.h).
#include <string>

namespace helmcal::report {

// A double literal with 17 significant digits: the value survives the trip through the text
// exactly, and it stays a double ("1.0", not "1").
std::string c_double(double v);

// Text for inside a /* */ comment: no "*/" that would end it early, no line breaks.
std::string comment_safe(std::string s);

// Whether s is a non-empty run of letters, digits and '_' (a C identifier, or the part of one
// after a prefix: a leading digit is allowed).
bool c_identifier_part(const std::string& s);

}  // namespace helmcal::report
