#include "live/live_state.hpp"

namespace helmcal::live {

using nlohmann::json;

LiveState::LiveState()
    : state_{{"state", "idle"},        {"reason", ""},         {"step", 0},          {"steps", 0},
             {"step_name", ""},        {"step_location", ""},  {"points_done", 0},   {"points_total", 0},
             {"sweep", nullptr},       {"eta_s", nullptr},     {"supply", nullptr},  {"sensor", nullptr},
             {"reference", nullptr},   {"earth_field", nullptr}, {"preview", nullptr}, {"prompt", nullptr},
             {"last_point", nullptr},  {"report", nullptr},    {"run_dir", ""},      {"coverage", json::array()},
             {"log", json::array()},   {"playback", nullptr},  {"playback_trace", json::array()},
             {"seq", 0}} {}

json LiveState::apply(json event) {
  event["seq"] = ++seq_;
  const std::string type = event.value("type", "");
  for (auto it = event.begin(); it != event.end(); ++it) {
    if (it.key() == "type" || it.key() == "log" || it.key() == "point" || it.key() == "trace") continue;
    state_[it.key()] = it.value();
  }
  if (type == "point" && event.contains("last_point")) {
    const json& p = event["last_point"];
    state_["coverage"].push_back({{"sweep", p["sweep"]}, {"target_ut", p["target_ut"]}, {"measured_ut", p["measured_ut"]}});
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
