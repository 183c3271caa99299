#pragma once
// The ambient change the monitor recorded over a campaign (docs/ambient.md): d per point against
// the time since the campaign's first point, per coil axis and its magnitude, with the watch
// threshold when the procedure has one.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace helmcal::report {

struct AmbientSeries {
  std::vector<double> t_s;                  // since the first point with a monitor reading
  std::vector<Eigen::Vector3d> change_ut;   // mean d over each point, coil frame
  std::vector<double> spread_ut;            // how far d moved within each point
};

// measurements.csv's ambient columns, one entry per point of the primary sensor (the first
// sensor named in the file); empty when the file has none (no monitor, or an older file).
AmbientSeries load_ambient_series(const std::string& measurements_path);

std::string figure_ambient(const AmbientSeries& s, std::optional<double> threshold_ut);

}  // namespace helmcal::report
