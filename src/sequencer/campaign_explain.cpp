#include "sequencer/campaign_explain.hpp"

#include <spdlog/fmt/fmt.h>

namespace helmcal::sequencer {

std::string link_name(const SupplyFigures& supply, std::size_t link) {
  const std::string key = supply.link_key(link);
  const std::string prefix = "supply.links.";
  const std::string suffix = ".max_requests_per_s";
  if (key.rfind(prefix, 0) == 0 && key.size() > prefix.size() + suffix.size()) {
    return key.substr(prefix.size(), key.size() - prefix.size() - suffix.size());
  }
  return "link";
}

namespace {

// Requests per point of a sweep, or in all for another step.
double per(long count, const StepEstimate& e) {
  return e.points > 0 ? static_cast<double>(count) / static_cast<double>(e.points) : static_cast<double>(count);
}

std::string requests_text(const StepEstimate& e, const SupplyFigures& supply) {
  std::string out;
  for (std::size_t l = 0; l < e.requests.size(); ++l) {
    const double n = per(e.requests[l], e);
    const double min_interval_s = l < supply.link_min_interval_s.size() ? supply.link_min_interval_s[l] : 0.0;
    out += fmt::format("{}{} {:.1f}", out.empty() ? "" : ", ", link_name(supply, l), n);
    // What those requests cost at the link's pace alone, when it has one.
    if (min_interval_s > 0) out += fmt::format(" ({:.2f} s)", n * min_interval_s);
  }
  return out;
}

}  // namespace

std::string explain_estimate(const CampaignEstimate& estimate, const SupplyFigures& supply) {
  std::string out = fmt::format("  {:<4} {:<16} {:>10} {:>9} {:>9} {:>9} {:>8}  {:>6}  {}\n", "step", "", "time",
                                "settle", "sampling", "supply", "other", "flips",
                                "requests per link (a sweep's per point, with their time at the link's pace)");
  for (std::size_t i = 0; i < estimate.steps.size(); ++i) {
    const StepEstimate& e = estimate.steps[i];
    if (e.seconds <= 0) continue;
    out += fmt::format("  {:<4} {:<16} {:>10} {:>9} {:>9} {:>9} {:>8}  {:>6}  {}\n", i + 1, e.name,
                       duration_text(e.seconds), duration_text(e.settle_s), duration_text(e.sampling_s),
                       duration_text(e.supply_s()), duration_text(e.other_s), e.flips, requests_text(e, supply));
  }
  for (std::size_t i = 0; i < estimate.steps.size(); ++i) {
    const StepEstimate& e = estimate.steps[i];
    if (e.points <= 0) continue;
    std::string kinds;
    for (std::size_t k = 0; k < kRequestKinds; ++k) {
      if (e.requests_by_kind[k] == 0) continue;
      kinds += fmt::format("{}{} {:.1f}", kinds.empty() ? "" : ", ", to_string(static_cast<RequestKind>(k)),
                           per(e.requests_by_kind[k], e));
    }
    out += fmt::format("  step {} ({}): {} points; requests per point: {}; relay flips per point {:.2f}\n", i + 1,
                       e.name, e.points, kinds, per(e.flips, e));
  }
  return out;
}

}  // namespace helmcal::sequencer
