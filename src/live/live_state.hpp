#pragma once
// The live view's model: one JSON snapshot of the run (what GET /state returns) that each event
// updates. An event is a JSON object with a "type" and the /state fields that changed; apply()
// merges them, keeps the coverage list (one entry per point) and the log tail, and numbers the
// event ("seq") so a client can tell it lost some. Used on the server's thread only.
#include <nlohmann/json.hpp>

namespace helmcal::live {

class LiveState {
 public:
  LiveState();

  // Merges `event` and returns it numbered. Points also go to "coverage", log lines to "log".
  nlohmann::json apply(nlohmann::json event);

  // The snapshot, with the whole coverage list and log tail (the page's first paint).
  const nlohmann::json& snapshot() const { return state_; }

  static constexpr std::size_t kLogTail = 200;

 private:
  nlohmann::json state_;
  long seq_ = 0;
};

}  // namespace helmcal::live
