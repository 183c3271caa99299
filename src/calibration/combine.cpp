#include "calibration/combine.hpp"

#include <algorithm>
#include <map>

namespace helmcal::calibration {

namespace {
// point -> (sweep index -> samples) for the points each sweep holds.
using PointTable = std::map<long, std::vector<const PointSamples*>>;

PointTable tabulate(const std::vector<OrientationSweep>& sweeps) {
  PointTable table;
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    for (const PointSamples& p : sweeps[k].points) {
      auto& row = table[p.point];
      row.resize(sweeps.size(), nullptr);
      row[k] = &p;
    }
  }
  return table;
}

bool complete(const std::vector<const PointSamples*>& row) {
  return std::all_of(row.begin(), row.end(), [](const PointSamples* p) { return p != nullptr; });
}
}  // namespace

Vec3 mean_reading_ut(const PointSamples& point) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& r : point.readings_ut) sum += r;
  return point.readings_ut.empty() ? sum : Vec3(sum / static_cast<double>(point.readings_ut.size()));
}

std::vector<CombinedSample> average_orientations(const std::vector<OrientationSweep>& sweeps) {
  std::vector<CombinedSample> out;
  if (sweeps.empty()) return out;
  for (const auto& [point, row] : tabulate(sweeps)) {
    if (!complete(row)) continue;
    std::size_t samples = row.front()->readings_ut.size();
    for (const PointSamples* p : row) samples = std::min(samples, p->readings_ut.size());
    Vec3 target = Vec3::Zero();
    for (const PointSamples* p : row) target += p->target_ut;
    target /= static_cast<double>(row.size());
    for (std::size_t s = 0; s < samples; ++s) {
      Vec3 sum = Vec3::Zero();
      for (const PointSamples* p : row) sum += p->readings_ut[s];
      out.push_back({point, sum / static_cast<double>(row.size()), target});
    }
  }
  return out;
}

Mat3 residual_factor(const std::vector<OrientationSweep>& sweeps) {
  Mat3 sum = Mat3::Zero();
  if (sweeps.empty()) return sum;
  for (const OrientationSweep& s : sweeps) sum += s.rotation;
  return sum / static_cast<double>(sweeps.size());
}

std::vector<long> points_missing_somewhere(const std::vector<OrientationSweep>& sweeps) {
  std::vector<long> missing;
  for (const auto& [point, row] : tabulate(sweeps)) {
    if (!complete(row)) missing.push_back(point);
  }
  return missing;
}

std::vector<Sample> to_samples(const std::vector<CombinedSample>& rows) {
  std::vector<Sample> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    Sample s;
    s.reading_ut = r.reading_ut;
    s.point = r.point;
    s.applied_ut = r.target_ut;
    out.push_back(s);
  }
  return out;
}

}  // namespace helmcal::calibration
