#include "runfolder/hil_file.hpp"

#include <cmath>

namespace helmcal::runfolder {

using nlohmann::json;

void to_json(json& j, const HilFile& f) {
  json timeouts = json::array();
  for (const HilTimeout& t : f.timeouts) {
    timeouts.push_back({{"client", t.client}, {"t_s", number_json(t.t_s)}, {"zero_after_s", number_json(t.zero_after_s)}});
  }
  j = {
      {"schema_version", f.schema_version},
      {"budget_hz", number_json(f.budget_hz)},
      {"client_timeout_ms", f.client_timeout_ms},
      {"clients", f.clients},
      {"updates", f.updates},
      {"refused", f.refused},
      {"latency_p50_ms", number_json(f.latency_p50_ms)},
      {"latency_p99_ms", number_json(f.latency_p99_ms)},
      {"latency_max_ms", number_json(f.latency_max_ms)},
      {"reply_p99_ms", number_json(f.reply_p99_ms)},
      {"settled_sets", f.settled_sets},
      {"settled_max_ms", number_json(f.settled_max_ms)},
      {"rate_hz", number_json(f.rate_hz)},
      {"tracked", f.tracked},
      {"tracking_rms_ut", vec3_json(f.tracking_rms_ut)},
      {"tracking_rms_norm_ut", number_json(f.tracking_rms_norm_ut)},
      {"timeouts", timeouts},
      {"ended", f.ended},
      {"time", f.time},
  };
}

void from_json(const json& j, HilFile& f) {
  f.schema_version = read_schema_version(j, HilFile::kFileName);
  f.budget_hz = number_from(j.at("budget_hz"));
  f.client_timeout_ms = j.at("client_timeout_ms").get<int>();
  f.clients = j.at("clients").get<long>();
  f.updates = j.at("updates").get<long>();
  f.refused = j.at("refused").get<long>();
  f.latency_p50_ms = number_from(j.at("latency_p50_ms"));
  f.latency_p99_ms = number_from(j.at("latency_p99_ms"));
  f.latency_max_ms = number_from(j.at("latency_max_ms"));
  // Absent from a file written before the loop's sets and the settled ones were told apart.
  f.reply_p99_ms = j.contains("reply_p99_ms") ? number_from(j.at("reply_p99_ms")) : std::nan("");
  f.settled_sets = j.value("settled_sets", 0L);
  f.settled_max_ms = j.contains("settled_max_ms") ? number_from(j.at("settled_max_ms")) : std::nan("");
  f.rate_hz = number_from(j.at("rate_hz"));
  f.tracked = j.at("tracked").get<long>();
  f.tracking_rms_ut = vec3_from(j.at("tracking_rms_ut"));
  f.tracking_rms_norm_ut = number_from(j.at("tracking_rms_norm_ut"));
  f.timeouts.clear();
  for (const json& t : array_at(j, "timeouts")) {
    f.timeouts.push_back({t.at("client").get<long>(), number_from(t.at("t_s")), number_from(t.at("zero_after_s"))});
  }
  f.ended = j.at("ended").get<std::string>();
  f.time = j.at("time").get<std::string>();
}

}  // namespace helmcal::runfolder
