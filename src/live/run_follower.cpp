#include "live/run_follower.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "common/error.hpp"
#include "runfolder/json_values.hpp"
#include "live/live_observer.hpp"
#include "live/preview.hpp"
#include "runfolder/file_names.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/run_folder.hpp"

namespace helmcal::live {

// A vector as the page reads it: [x, y, z], a non-finite component null.
using runfolder::vec3_json;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// The whole lines appended since `offset`; offset moves past them, a partial last line waits.
std::vector<std::string> new_lines(const fs::path& path, std::uint64_t& offset) {
  std::vector<std::string> lines;
  std::ifstream in(path, std::ios::binary);
  if (!in) return lines;
  in.seekg(static_cast<std::streamoff>(offset));
  std::string chunk((std::istreambuf_iterator<char>(in)), {});
  std::size_t start = 0;
  for (auto nl = chunk.find('\n'); nl != std::string::npos; nl = chunk.find('\n', start)) {
    lines.push_back(chunk.substr(start, nl - start));
    start = nl + 1;
  }
  offset += start;
  return lines;
}

}  // namespace

RunFollower::RunFollower(const std::string& run_dir, LiveServer& server) : run_dir_(run_dir), server_(server) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir) || !fs::exists(dir / runfolder::kJournalFileName) ||
      !fs::exists(dir / runfolder::kProcedureFileName)) {
    throw InputError(fmt::format("serve {}: not a run folder (it needs journal.jsonl and procedure.yaml): give the "
                                 "folder `helmcal run` printed", run_dir));
  }
  procedure_ = sequencer::parse_procedure(
      sequencer::read_text_file((dir / runfolder::kProcedureFileName).string(), "the run's procedure"),
      (dir / runfolder::kProcedureFileName).string());
  for (const auto& step : procedure_.steps) {
    if (const auto* s = std::get_if<sequencer::SweepStep>(&step.body)) points_total_ += s->points;
  }
  server_.publish({{"type", "state"}, {"run_dir", run_dir}, {"points_total", points_total_}, {"steps", procedure_.steps.size()}});
  thread_ = std::thread([this] {
    while (!stop_) {
      try {
        poll();
      } catch (const std::exception& e) {
        server_.publish({{"type", "log"}, {"log", {{"level", "error"}, {"line", std::string("serve: ") + e.what()}}}});
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
}

RunFollower::~RunFollower() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void RunFollower::poll() {
  follow_log();
  for (const std::string& line : new_lines(fs::path(run_dir_) / runfolder::kJournalFileName, journal_offset_)) {
    if (line.empty()) continue;
    on_record(json::parse(line));
  }
  if (ended_ && !report_announced_ && fs::exists(fs::path(run_dir_) / runfolder::kReportFileName)) {
    report_announced_ = true;
    server_.publish(done_event(outcome_, reason_, true));
  }
}

void RunFollower::follow_log() {
  for (const std::string& line : new_lines(fs::path(run_dir_) / runfolder::kCampaignLogFileName, log_offset_)) {
    // "[time] [campaign] [level] text": the same lines the engine's observer forwards.
    const auto level_start = line.find("] [", line.find("] [") + 1);
    if (level_start == std::string::npos) continue;
    const auto level_end = line.find(']', level_start + 3);
    if (level_end == std::string::npos) continue;
    const std::string level = line.substr(level_start + 3, level_end - level_start - 3);
    if (level == "debug" || level == "trace") continue;
    server_.publish({{"type", "log"}, {"log", {{"level", level}, {"line", line.substr(std::min(line.size(), level_end + 2))}}}});
  }
}

void RunFollower::publish_step(int index) {
  if (index < 0 || index >= static_cast<int>(procedure_.steps.size())) return;
  const auto& step = procedure_.steps[static_cast<std::size_t>(index)];
  std::string name = step.kind();
  if (const auto* s = std::get_if<sequencer::SweepStep>(&step.body)) name += " " + std::string(hardware::to_string(s->orientation));
  server_.publish({{"type", "step"}, {"step", index + 1}, {"steps", procedure_.steps.size()}, {"step_kind", step.kind()},
                   {"step_name", name}, {"step_location", step.location}});
}

void RunFollower::on_record(const json& r) {
  const std::string event = r.value("event", "");
  if (event == "start") {
    ended_ = report_announced_ = false;
    publish_step(0);
  } else if (event == "state") {
    server_.publish({{"type", "state"}, {"state", r.value("to", "")}, {"reason", r.value("reason", "")}});
  } else if (event == "point") {
    on_point(r);
  } else if (event == "step_done") {
    const int index = r.value("step", 0);
    if (r.contains("earth_field_ut")) {
      server_.publish({{"type", "earth_field"}, {"earth_field", {{"field_ut", r["earth_field_ut"]}, {"sigma_ut", nullptr},
                       {"magnitude_ut", std::hypot(r["earth_field_ut"][0].get<double>(), r["earth_field_ut"][1].get<double>(), r["earth_field_ut"][2].get<double>())}}}});
    }
    if (r.value("kind", "") == "sweep") {
      const auto& s = std::get<sequencer::SweepStep>(procedure_.steps.at(static_cast<std::size_t>(index)).body);
      server_.publish(preview_of((fs::path(run_dir_) / runfolder::MeasurementsFile::kFileName).string(), std::string(hardware::to_string(s.orientation))));
    }
    publish_step(index + 1);
  } else if (event == "end") {
    ended_ = true;
    outcome_ = r.value("outcome", "");
    reason_ = r.value("reason", "");
    const bool has_report = fs::exists(fs::path(run_dir_) / runfolder::kReportFileName);
    report_announced_ = has_report;
    server_.publish(done_event(outcome_, reason_, has_report));
  }
}

void RunFollower::on_point(const json& r) {
  const int index = r.value("step", 0);
  if (!done_[index].insert(r.value("point", 0L)).second) return;   // a resume's record of a point seen
  long points_done = 0;
  for (const auto& [step, points] : done_) points_done += static_cast<long>(points.size());
  long sweep_total = 0;
  if (const auto* s = std::get_if<sequencer::SweepStep>(&procedure_.steps.at(static_cast<std::size_t>(index)).body)) sweep_total = s->points;
  json e{{"type", "point"},
         {"points_done", points_done},
         {"points_total", points_total_},
         {"eta_s", nullptr},
         {"sweep", {{"name", r.value("orientation", "")}, {"done", done_[index].size()}, {"total", sweep_total}, {"eta_s", nullptr}}}};
  // The point's rows, as the journal record carries them (runfolder/measurements_file.hpp): each
  // sensor's in turn, the primary's first. Each sensor's mean is of its usable samples, as the
  // engine's is; the journal has no sample rate (0: not known).
  struct SensorMean {
    std::string sensor;
    Eigen::Vector3d sum_ut = Eigen::Vector3d::Zero();
    int samples = 0;
  };
  std::vector<SensorMean> means;
  std::istringstream rows(r.value("csv_rows", ""));
  for (std::string line; std::getline(rows, line);) {
    const auto row = runfolder::parse_measurement_row(line);
    if (!row) continue;
    auto it = std::find_if(means.begin(), means.end(), [&row](const SensorMean& m) { return m.sensor == row->sensor; });
    if (it == means.end()) it = means.insert(means.end(), SensorMean{row->sensor});
    e["supply"] = {{"set_a", vec3_json(row->set_a)}, {"readback_a", vec3_json(row->readback_a)}};
    e["last_point"] = {{"sweep", row->orientation}, {"point", row->point}, {"sensor", means.front().sensor},
                       {"target_ut", vec3_json(row->target_sensor_ut)}};
    if (!row->usable()) continue;
    it->sum_ut += row->field_ut;
    ++it->samples;
  }
  if (means.empty()) {
    server_.publish(std::move(e));
    return;
  }
  json sensors = json::array();
  for (const SensorMean& m : means) {
    sensors.push_back({{"sensor", m.sensor},
                       {"field_ut", m.samples > 0 ? vec3_json(m.sum_ut / m.samples) : json(nullptr)},
                       {"rate_hz", 0.0}});
  }
  e["last_point"]["measured_ut"] = sensors.front()["field_ut"];
  if (means.front().samples > 0) e["sensor"] = {{"field_ut", sensors.front()["field_ut"]}, {"rate_hz", 0.0}};
  e["sensors"] = std::move(sensors);
  server_.publish(std::move(e));
}

}  // namespace helmcal::live
