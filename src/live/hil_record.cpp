#include "live/hil_record.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "common/percentile.hpp"
#include "runfolder/hil_rows_file.hpp"

namespace helmcal::live {

HilRecord::HilRecord(const std::string& run_dir, double budget_hz, int client_timeout_ms, bool with_ambient)
    : run_dir_(run_dir),
      with_ambient_(with_ambient),
      rows_((std::filesystem::path(run_dir) / runfolder::HilRowsFile::kFileName).string()) {
  if (rows_.size() == 0) rows_.append_synced(runfolder::hil_rows_header(with_ambient));
  file_.budget_hz = budget_hz;
  file_.client_timeout_ms = client_timeout_ms;
}

void HilRecord::on_set(const HilSetEvent& e) {
  std::optional<Eigen::Vector3d> ambient;
  if (with_ambient_) ambient = e.ambient_ut.value_or(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  rows_.append_synced(runfolder::to_csv(runfolder::HilRow{
      .client = e.client,
      .id = e.id,
      .client_t_s = e.client_t_s,
      .received_t_s = e.received_t_s,
      .applied_t_s = e.applied_t_s,
      .result = e.result,
      .field_ut = e.field_ut,
      .set_a = e.set_a,
      .read_a = e.read_a,
      .reference_t_s = e.reference_t_s,
      .reference_ut = e.reference_ut,
      .sensor_t_s = e.sensor_t_s,
      .sensor_ut = e.sensor_ut,
      .held_until_t_s = e.held_until_t_s,
      .written_t_s = e.written_t_s,
      .ambient_ut = ambient}));
  if (!e.applied) return;
  if (std::isfinite(e.written_t_s)) {
    latency_ms_.push_back(1000.0 * (e.written_t_s - e.received_t_s));
    reply_ms_.push_back(1000.0 * (e.applied_t_s - e.received_t_s));
  } else {
    settled_ms_.push_back(1000.0 * (e.applied_t_s - e.received_t_s));
  }
  ClientSpan& span = spans_[e.client];
  if (span.applied == 0) span.first_received_t_s = e.received_t_s;
  span.last_received_t_s = e.received_t_s;
  ++span.applied;
  if (e.reference_ut.allFinite()) {
    const Eigen::Vector3d d = e.reference_ut - e.field_ut;
    tracking_sum_sq_ += d.cwiseProduct(d);
    tracking_norm_sum_sq_ += d.squaredNorm();
    ++file_.tracked;
  }
}

void HilRecord::on_timeout(long client, double t_s, double zero_after_s) {
  file_.timeouts.push_back({client, t_s, zero_after_s});
}

runfolder::HilFile HilRecord::finish(const HilOutcome& outcome, const std::string& time) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  file_.clients = outcome.clients;
  file_.updates = outcome.updates;
  file_.refused = outcome.refused;
  file_.latency_p50_ms = latency_ms_.empty() ? nan : percentile(latency_ms_, 0.50);
  file_.latency_p99_ms = latency_ms_.empty() ? nan : percentile(latency_ms_, 0.99);
  file_.latency_max_ms = latency_ms_.empty() ? nan : percentile(latency_ms_, 1.0);
  file_.reply_p99_ms = reply_ms_.empty() ? nan : percentile(reply_ms_, 0.99);
  file_.settled_sets = static_cast<long>(settled_ms_.size());
  file_.settled_max_ms = settled_ms_.empty() ? nan : percentile(settled_ms_, 1.0);
  // Over each client's sets, first to last: the pace it kept, not the waits between clients.
  double intervals = 0.0;
  double span_s = 0.0;
  for (const auto& [client, span] : spans_) {
    if (span.applied < 2) continue;
    intervals += static_cast<double>(span.applied - 1);
    span_s += span.last_received_t_s - span.first_received_t_s;
  }
  file_.rate_hz = span_s > 0 ? intervals / span_s : nan;
  if (file_.tracked > 0) {
    const double n = static_cast<double>(file_.tracked);
    file_.tracking_rms_ut = (tracking_sum_sq_ / n).cwiseSqrt();
    file_.tracking_rms_norm_ut = std::sqrt(tracking_norm_sum_sq_ / n);
  } else {
    file_.tracking_rms_ut = Eigen::Vector3d::Constant(nan);
    file_.tracking_rms_norm_ut = nan;
  }
  file_.ended = outcome.ended;
  file_.time = time;
  write_file_atomically((std::filesystem::path(run_dir_) / runfolder::HilFile::kFileName).string(),
                        runfolder::file_text(file_));
  return file_;
}

}  // namespace helmcal::live
