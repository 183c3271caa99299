#pragma once
// A playback profile: the field to make in the fixture frame over time. The file is CSV with '#'
// comments and the columns t_s,bx_ut,by_ut,bz_ut found by name (other columns may stand beside
// them, so `helmcal orbit`'s output plays as it is); time starts at 0 and increases.
#include <string>
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::playback {

using calibration::Vec3;

struct ProfileSample {
  double t_s = 0.0;
  Vec3 field_ut = Vec3::Zero();  // fixture frame
  int line = 0;                  // of the file, for messages
};

struct Profile {
  std::string source;  // the file's path, for messages
  std::vector<ProfileSample> samples;

  double duration_s() const { return samples.empty() ? 0.0 : samples.back().t_s; }
  // "FILE:LINE" of sample i.
  std::string where(std::size_t i) const;
};

// Throws InputError "FILE:LINE: what, and what to do" for a missing column, a value that is not
// a finite number, a first time other than 0, a time that does not increase, or no rows.
Profile read_profile_csv(const std::string& path);
Profile parse_profile_csv(std::string text, const std::string& source);

}  // namespace helmcal::playback
