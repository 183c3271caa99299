#include "sequencer/sensor_alignment.hpp"

#include <set>

#include "calibration/combine.hpp"
#include "calibration/relative_alignment.hpp"

namespace helmcal::sequencer {

namespace {

using PointKey = std::pair<Orientation, long>;

// The mean usable reading of each point a sensor has, by orientation and point.
std::map<PointKey, Vec3> point_means(const SensorSweeps& sweeps) {
  std::map<PointKey, Vec3> out;
  for (const auto& entry : sweeps) {
    for (const calibration::PointSamples& p : entry.second.points) {
      if (!p.readings_ut.empty()) out[{entry.first, p.point}] = calibration::mean_reading_ut(p);
    }
  }
  return out;
}

}  // namespace

std::optional<runfolder::AlignmentFile> align_sensors(
    const std::vector<std::pair<std::string, calibration::CalibrationReport>>& reports,
    const std::map<std::string, SensorSweeps>& sweeps) {
  std::vector<std::pair<std::string, const calibration::CalibrationReport*>> fitted;
  for (const auto& entry : reports) {
    if (entry.second.vector && sweeps.count(entry.first)) fitted.emplace_back(entry.first, &entry.second);
  }
  if (fitted.size() < 2) return std::nullopt;

  // The residual compares the sensors at the same points: those every fitted sensor has (an
  // optional one left out mid-campaign has fewer).
  std::vector<std::map<PointKey, Vec3>> means;
  for (const auto& f : fitted) means.push_back(point_means(sweeps.at(f.first)));
  std::vector<PointKey> common;
  for (const auto& entry : means.front()) {
    bool everywhere = true;
    for (const auto& m : means) everywhere = everywhere && m.count(entry.first);
    if (everywhere) common.push_back(entry.first);
  }

  std::vector<calibration::AlignmentSensor> sensors;
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const calibration::CalibrationReport& rep = *fitted[i].second;
    calibration::AlignmentSensor s;
    s.name = fitted[i].first;
    s.rotation = rep.vector->rotation;
    s.rotation_covariance_rad2 = rep.vector->rotation_covariance_rad2;
    std::vector<Vec3> raw_ut;
    for (const PointKey& key : common) raw_ut.push_back(means[i].at(key));
    s.corrected_fixture_ut = calibration::corrected_fixture_ut(*rep.vector, raw_ut, rep.field_ut);
    sensors.push_back(std::move(s));
  }
  return runfolder::alignment_file(sensors, calibration::relative_alignments(sensors));
}

}  // namespace helmcal::sequencer
