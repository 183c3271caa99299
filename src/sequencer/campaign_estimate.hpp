#pragma once
// The predicted duration of a campaign from the lab's figures, before anything is opened: the
// supply's request budget (max_requests_per_s per link), slew limit, ramp step and readback
// polling, the procedures' settle times, the sensor's and the reference's sample rates and the
// number of samples; a playback by its profile's schedule, or by what the supply needs where it
// cannot keep that (sequencer/playback_pace.hpp). Operator prompts are excluded (they take what the operator takes). The
// model replays what the driver does per point (modbus_coil_supply.cpp: the ramp sized by elapsed
// time and the links' pace, the readback polled with the statuses its blocks hold, the other
// statuses; then settle and sampling) on a clock of its own, the links at once, so a paced link
// costs what it costs there. Pure: no hardware, no real time.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sequencer/procedure.hpp"
#include "sequencer/supply_figures.hpp"
#include "sequencer/supply_model.hpp"

namespace helmcal::sequencer {

struct CampaignFigures {
  SupplyFigures supply;
  Mat3 matrix_ut_per_a = Mat3::Identity() * kDefaultCoilConstantUtPerA;  // configured K
  double sensor_rate_hz = 75.0;
  double reference_rate_hz = 20.0;
  int self_test_samples = 4;
  // The sequencer's own cost per point (CSV append, journal fsync): bench/sequencer_bench.
  double overhead_s_per_point = 0.002;
};

struct StepEstimate {
  std::string kind;       // "sweep", ...
  std::string location;   // procedures/x.yaml:12:5
  std::string name;       // "sweep initial", "earth_field", ...
  double seconds = 0;
  long points = 0;        // sweeps only
  // Where the time goes (`helmcal validate --explain`): the procedure's settle times, waiting for
  // samples, the sequencer's own cost and the procedure's waits; the rest is the supply's
  // (its requests at the links' pace, the ramps at the slew limit, the readback polls).
  double settle_s = 0;
  double sampling_s = 0;
  double other_s = 0;
  double supply_s() const { return seconds - settle_s - sampling_s - other_s; }
  std::vector<long> requests;                 // per link (SupplyFigures::link_min_interval_s)
  std::array<long, kRequestKinds> requests_by_kind{};
  long flips = 0;                             // polarity relay changes
};

struct CampaignEstimate {
  std::vector<StepEstimate> steps;  // one per procedure step, in order (prompts at 0 s)
  double total_s = 0;
  int prompts = 0;                  // excluded from total_s
};

CampaignEstimate estimate_campaign(const Procedure& procedure, const CampaignFigures& figures);

// One sweep alone, starting from zero current (what each sweep's log line compares against).
double estimate_sweep_s(const SweepStep& sweep, const CampaignFigures& figures);

// "14.2 s", "3 min 05 s", "1 h 02 min"
std::string duration_text(double seconds);

}  // namespace helmcal::sequencer
