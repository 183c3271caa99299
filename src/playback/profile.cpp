#include "playback/profile.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/csv_reader.hpp"
#include "common/error.hpp"

namespace helmcal::playback {
namespace {

constexpr const char* kHint = "a playback profile needs the columns t_s,bx_ut,by_ut,bz_ut";

Profile read(CsvReader& csv, const std::string& source) {
  csv.read_header(kHint);
  const std::size_t t = csv.column("t_s", kHint);
  const std::size_t bx = csv.column("bx_ut", kHint), by = csv.column("by_ut", kHint), bz = csv.column("bz_ut", kHint);
  Profile p;
  p.source = source;
  p.samples.reserve(csv.line_count_bound());
  while (csv.next_row()) {
    ProfileSample s;
    s.line = csv.line_number();
    s.t_s = csv.number(t);
    s.field_ut = Vec3(csv.number(bx), csv.number(by), csv.number(bz));
    if (!std::isfinite(s.t_s) || !s.field_ut.allFinite()) {
      throw InputError(fmt::format("{}a time or field is not finite; fix or remove the row", csv.where()));
    }
    if (p.samples.empty() && s.t_s != 0.0) {
      throw InputError(fmt::format("{}the first t_s is {} s; a profile starts at t_s = 0 (shift its times)",
                                   csv.where(), s.t_s));
    }
    if (!p.samples.empty() && !(s.t_s > p.samples.back().t_s)) {
      throw InputError(fmt::format("{}t_s = {} s does not increase (the row before has {} s); sort the rows or "
                                   "remove the repeated time",
                                   csv.where(), s.t_s, p.samples.back().t_s));
    }
    p.samples.push_back(s);
  }
  if (p.samples.empty()) {
    throw InputError(fmt::format("{}: the profile has a header but no rows; {}", source, kHint));
  }
  return p;
}

}  // namespace

std::string Profile::where(std::size_t i) const { return fmt::format("{}:{}", source, samples.at(i).line); }

Profile read_profile_csv(const std::string& path) {
  CsvReader csv = CsvReader::open(path);
  return read(csv, path);
}

Profile parse_profile_csv(std::string text, const std::string& source) {
  CsvReader csv(std::move(text), source);
  return read(csv, source);
}

}  // namespace helmcal::playback
