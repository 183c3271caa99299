#pragma once
// The live view's model: one JSON snapshot of the run (what GET /state returns) that each event
// updates. An event is a JSON object with a "type" and the /state fields that changed; apply()
// merges them, keeps the coverage list (one entry per point and sensor, each naming its sensor),
// every sensor's latest reading ("sensors", by name, in the order they appeared), the playback's
// trace (the last kTraceTail updates: target and reference) and the log tail, and numbers the
// event ("seq") so a client can tell it lost some. page.js merges events the same way. Used on
// the server's thread only.
#include <string>

#include <nlohmann/json.hpp>

namespace helmcal::live {

class LiveState {
 public:
  LiveState();

  // Merges `event` and returns it numbered. A point goes to "coverage" once per sensor of its
  // "sensors" list (or, for an event without one, once as its "last_point" with its "sensor",
  // "sensor" when it names none); its readings update "sensors" by name. Playback updates go to
  // "playback_trace", log lines to "log".
  nlohmann::json apply(nlohmann::json event);

  // The snapshot, with the whole coverage list and log tail (the page's first paint).
  const nlohmann::json& snapshot() const { return state_; }

  static constexpr std::size_t kLogTail = 200;
  // 10 minutes of a 1 Hz orbit: what the page's trace shows; the whole playback is in playback.csv.
  static constexpr std::size_t kTraceTail = 600;

 private:
  void merge_sensor_readings(const nlohmann::json& readings);

  nlohmann::json state_;
  long seq_ = 0;
};

// The name a point or coverage entry gives its sensor: a one-sensor run's, and older events', is
// "sensor".
std::string sensor_of(const nlohmann::json& entry);

}  // namespace helmcal::live
