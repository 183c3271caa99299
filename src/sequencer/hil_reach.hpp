#pragma once
// What a `helmcal hil` client may ask (docs/hil.md): a field is applied only when its currents are
// within the supply's limit and, once a field is applied, within what the slew limit moves in one
// update period; and the fastest update rate the lab sustains, counted from the driver's requests
// at each link's pace as the campaign prediction and the playback pace check count them
// (supply_model.hpp). Pure: no hardware, no real time.
#include <optional>
#include <string>

#include "hardware/units.hpp"
#include "sequencer/supply_figures.hpp"

namespace helmcal::sequencer::hil {

using hardware::Mat3;
using hardware::Vec3;

struct Reach {
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();  // K used (earth_field step or cage.json)
  Vec3 earth_field_ut = Vec3::Zero();            // E_hat
  double max_current_a = 0.0;                    // supply.limits.max_current_a
  double max_slew_a_per_s = 0.0;                 // supply.limits.max_slew_a_per_s; 0: none
};

struct ReachCheck {
  Vec3 current_a = Vec3::Zero();  // I = K^-1 (b - E_hat - d)
  std::string refusal;            // why the field is out of reach; empty when it is within
};

// `from_a`: the currents applied now, or nullopt when none is (the first set of a session ramps
// from zero at the slew limit, however long that takes). `period_s`: the client's update period.
// `ambient_change_ut`: the monitor's filtered ambient change d that `ambient: cancel` also takes
// out (docs/ambient.md); zero otherwise.
ReachCheck check_reach(const Reach& reach, const Vec3& field_ut, const std::optional<Vec3>& from_a, double period_s,
                       const Vec3& ambient_change_ut = Vec3::Zero());

// The update rate the lab sustains for a set that moves each channel by `step_a` (no polarity
// flip) after the first: one over the time of the driver's requests for it
// (CoilSupply::command_currents: the setpoint writes, one readback poll with the statuses). The
// coils' own settling is not in it: a step the slew check allows settles within a few L/R times,
// which the session's tracking figure (reference against the field asked) shows.
double update_budget_hz(const SupplyFigures& supply, double step_a = 0.01);

}  // namespace helmcal::sequencer::hil
