#include "live/live_state.hpp"

#include <algorithm>
#include <string>

namespace helmcal::live {

using nlohmann::json;

std::string sensor_of(const json& entry) {
  const auto it = entry.find("sensor");
  return it != entry.end() && it->is_string() ? it->get<std::string>() : std::string("sensor");
}

LiveState::LiveState()
    : state_{{"state", "idle"},        {"reason", ""},         {"step", 0},          {"steps", 0},
             {"step_name", ""},        {"step_location", ""},  {"points_done", 0},   {"points_total", 0},
             {"sweep", nullptr},       {"eta_s", nullptr},     {"supply", nullptr},  {"sensor", nullptr},
             {"sensors", json::array()},
             {"reference", nullptr},   {"earth_field", nullptr}, {"preview", nullptr}, {"prompt", nullptr},
             {"last_point", nullptr},  {"report", nullptr},    {"run_dir", ""},      {"coverage", json::array()},
             {"log", json::array()},   {"playback", nullptr},  {"playback_trace", json::array()},
             {"seq", 0}} {}

// By name, so a sensor left out later (an optional one that failed) keeps its last reading on the
// page, and the primary stays first.
void LiveState::merge_sensor_readings(const json& readings) {
  if (!readings.is_array()) return;
  json& known = state_["sensors"];
  for (const json& r : readings) {
    const std::string name = sensor_of(r);
    auto it = std::find_if(known.begin(), known.end(), [&name](const json& k) { return sensor_of(k) == name; });
    if (it == known.end()) {
      known.push_back(r);
    } else {
      *it = r;
    }
  }
}

json LiveState::apply(json event) {
  event["seq"] = ++seq_;
  const std::string type = event.value("type", "");
  for (auto it = event.begin(); it != event.end(); ++it) {
    if (it.key() == "type" || it.key() == "log" || it.key() == "point" || it.key() == "trace" || it.key() == "sensors") continue;
    state_[it.key()] = it.value();
  }
  if (event.contains("sensors")) merge_sensor_readings(event["sensors"]);
  if (type == "point" && event.contains("last_point")) {
    const json& p = event["last_point"];
    const auto readings = event.find("sensors");
    if (readings != event.end() && readings->is_array() && !readings->empty()) {
      for (const json& r : *readings) {
        state_["coverage"].push_back({{"sweep", p["sweep"]}, {"sensor", sensor_of(r)}, {"target_ut", p["target_ut"]},
                                      {"measured_ut", r.value("field_ut", json(nullptr))}});
      }
    } else {
      state_["coverage"].push_back({{"sweep", p["sweep"]}, {"sensor", sensor_of(p)}, {"target_ut", p["target_ut"]},
                                    {"measured_ut", p.value("measured_ut", json(nullptr))}});
    }
  }
  if (type == "playback" && event.contains("trace")) {
    json& trace = state_["playback_trace"];
    trace.push_back(event["trace"]);
    if (trace.size() > kTraceTail) trace.erase(trace.begin());
  }
  if (type == "log" && event.contains("log")) {
    json& tail = state_["log"];
    tail.push_back(event["log"]);
    if (tail.size() > kLogTail) tail.erase(tail.begin());
  }
  return event;
}

}  // namespace helmcal::live
