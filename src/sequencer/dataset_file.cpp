#include "sequencer/dataset_file.hpp"

#include <cstdio>

#include "common/durable_file.hpp"


namespace helmcal::sequencer {

void write_dataset(const std::string& path, const std::vector<calibration::CombinedSample>& rows) {
  std::string text = "point,x,y,z,bx,by,bz\n";
  char buf[256];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r.point, r.reading_ut(0), r.reading_ut(1),
                  r.reading_ut(2), r.target_ut(0), r.target_ut(1), r.target_ut(2));
    text += buf;
  }
  write_file_atomically(path, text);
}

std::vector<calibration::Sample> to_samples(const std::vector<calibration::CombinedSample>& rows) {
  std::vector<calibration::Sample> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    calibration::Sample s;
    s.reading_ut = r.reading_ut;
    s.point = r.point;
    s.applied_ut = r.target_ut;
    out.push_back(s);
  }
  return out;
}

}  // namespace helmcal::sequencer
