#pragma once
// What `helmcal hil` records in its run folder (docs/hil.md): each set's row of hil.csv, synced
// as it is decided (runfolder/hil_rows_file.hpp), and at the end hil.json with the figures over
// them (runfolder/hil_file.hpp).
#include <map>
#include <string>
#include <vector>

#include "common/durable_file.hpp"
#include "live/hil_server.hpp"
#include "runfolder/hil_file.hpp"

namespace helmcal::live {

class HilRecord {
 public:
  // with_ambient: the session reads a monitor, and hil.csv has the ambient columns.
  HilRecord(const std::string& run_dir, double budget_hz, int client_timeout_ms, bool with_ambient = false);

  void on_set(const HilSetEvent& event);
  void on_timeout(long client, double t_s, double zero_after_s);
  // hil.json, written whole (atomically); returns what it holds.
  runfolder::HilFile finish(const HilOutcome& outcome, const std::string& time);

 private:
  struct ClientSpan {
    long applied = 0;
    double first_received_t_s = 0.0;
    double last_received_t_s = 0.0;
  };

  std::string run_dir_;
  bool with_ambient_;
  AppendFile rows_;
  runfolder::HilFile file_;
  std::vector<double> latency_ms_;  // commanded sets: received -> last write answered
  std::vector<double> reply_ms_;    // the same sets: received -> statuses read, the reply's moment
  std::vector<double> settled_ms_;  // sets that waited for the coils to settle: received -> settled
  std::map<long, ClientSpan> spans_;
  Eigen::Vector3d tracking_sum_sq_ = Eigen::Vector3d::Zero();
  double tracking_norm_sum_sq_ = 0.0;
};

}  // namespace helmcal::live
