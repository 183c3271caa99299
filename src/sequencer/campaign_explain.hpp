#pragma once
// `helmcal validate --explain`: where the predicted campaign time goes, step by step: the
// settle times, the waits for samples, the supply's share (requests at the links' pace, ramps,
// readback polls) and what it asks of each link, and the polarity relays' flips. So an operator
// sees what a preset or a procedure costs before the campaign, not after.
#include <string>

#include "sequencer/campaign_estimate.hpp"

namespace helmcal::sequencer {

// A table, one row per step that takes time (prompts, combine and calibrate are left out), then
// one line per sweep of what its requests per point are for.
std::string explain_estimate(const CampaignEstimate& estimate, const SupplyFigures& supply);

// "x" for supply.links.x.max_requests_per_s, "link" for the one shared link.
std::string link_name(const SupplyFigures& supply, std::size_t link);

}  // namespace helmcal::sequencer
