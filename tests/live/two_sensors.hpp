#pragma once
// A campaign of two magnetometers with a known truth, for the live view's tests: "adcs" (the
// primary) reads gain 1 and an offset, "boom" gain 1.5 and another offset. Each sensor's rows of a
// point are two samples 0.5 uT either side of its reading and a third marked invalid (far off, so
// a mean that took it in is plainly wrong), as the sweep records them: the primary's rows first.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "runfolder/measurements_file.hpp"
#include "sequencer/run_observer.hpp"

namespace helmcal::test {

struct SensorTruth {
  std::string name;
  double gain = 1.0;
  Eigen::Vector3d offset_ut = Eigen::Vector3d::Zero();
  Eigen::Vector3d reading_ut(const Eigen::Vector3d& target_ut) const { return gain * target_ut + offset_ut; }
};

inline const SensorTruth kAdcs{"adcs", 1.0, Eigen::Vector3d(3.0, -2.0, 1.0)};
inline const SensorTruth kBoom{"boom", 1.5, Eigen::Vector3d(-8.0, 4.0, 6.0)};

// A point's sensor-frame target, 50 uT: 24 directions spread over the sphere (a Fibonacci
// lattice), turned 180 deg about y for any sweep but the initial one, so no two coincide.
inline Eigen::Vector3d target_of(const std::string& sweep, long point) {
  constexpr double kPoints = 24.0;
  const double i = static_cast<double>(point % 24);
  const double z = 1.0 - (2.0 * i + 1.0) / kPoints;
  const double r = std::sqrt(1.0 - z * z);
  const double phi = 2.399963229728653 * i;   // the golden angle, rad
  const Eigen::Vector3d b = 50.0 * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
  return sweep == "initial" ? b : Eigen::Vector3d(-b(0), b(1), -b(2));
}

// The point's rows of every sensor in `sensors`, in that order.
inline std::vector<runfolder::MeasurementRow> point_rows(const std::string& sweep, long point,
                                                         const std::vector<SensorTruth>& sensors) {
  std::vector<runfolder::MeasurementRow> rows;
  const Eigen::Vector3d target = target_of(sweep, point);
  for (const SensorTruth& s : sensors) {
    for (int k = 0; k < 3; ++k) {
      runfolder::MeasurementRow r;
      r.orientation = sweep;
      r.point = point;
      r.sample = k;
      r.target_coil_ut = target;
      r.target_sensor_ut = target;
      r.set_a = target / 40.0;
      r.readback_a = target / 40.0;
      r.field_ut = s.reading_ut(target) + Eigen::Vector3d::Constant(k == 0 ? 0.5 : -0.5);
      if (k == 2) r.field_ut = Eigen::Vector3d::Constant(999.0);
      r.invalid = k == 2;
      r.time = "2026-12-23T04:00:00.000Z";
      r.sensor = s.name;
      rows.push_back(r);
    }
  }
  return rows;
}

// The engine's event for the point: each sensor's mean reading and a rate of its own.
inline sequencer::PointEvent point_event(const std::string& sweep, long point, const std::vector<SensorTruth>& sensors,
                                         long points_done, long points_total) {
  sequencer::PointEvent e;
  e.sweep = sweep;
  e.point = point;
  e.points_done = points_done;
  e.points_total = points_total;
  e.target_sensor_ut = target_of(sweep, point);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    e.sensors.push_back({sensors[i].name, sensors[i].reading_ut(e.target_sensor_ut), 10.0 * static_cast<double>(i + 1)});
  }
  e.measured_ut = e.sensors.front().measured_ut;
  e.sensor_rate_hz = e.sensors.front().rate_hz;
  return e;
}

}  // namespace helmcal::test
