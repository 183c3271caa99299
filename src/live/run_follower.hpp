#pragma once
// `helmcal serve RUN_DIR`: the live view of a run folder that another process writes (or wrote).
// The follower reads journal.jsonl (each record a whole synced line: a partial last line is left
// for the next poll), campaign.log's info lines and, after each sweep, measurements.csv for the
// preview, and publishes the same events the running engine's observer would. It polls on a
// thread of its own; the run's process is never touched.
#include <atomic>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "live/live_server.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::live {

class RunFollower {
 public:
  // Throws InputError when RUN_DIR is no run folder (no procedure.yaml or journal.jsonl).
  RunFollower(const std::string& run_dir, LiveServer& server);
  ~RunFollower();
  RunFollower(const RunFollower&) = delete;
  RunFollower& operator=(const RunFollower&) = delete;

  // One pass over what the files gained since the last (the thread calls it every 200 ms).
  void poll();

 private:
  void on_record(const nlohmann::json& record);
  void on_point(const nlohmann::json& record);
  void publish_step(int index);
  void follow_log();

  std::string run_dir_;
  LiveServer& server_;
  sequencer::Procedure procedure_;
  std::uint64_t journal_offset_ = 0, log_offset_ = 0;
  std::map<int, std::set<long>> done_;   // sweep step -> points on disk
  long points_total_ = 0;
  bool ended_ = false, report_announced_ = false;
  std::string outcome_, reason_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helmcal::live
