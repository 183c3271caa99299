#include "live/live_observer.hpp"
#include "hardware/lab_sensors.hpp"
#include "runfolder/json_values.hpp"

namespace helmcal::live {

// A vector as the page reads it: [x, y, z], a non-finite component null.
using runfolder::vec3_json;

using nlohmann::json;

void LiveObserver::on_state(const std::string&, const std::string& to, const std::string& reason) {
  server_.publish({{"type", "state"}, {"state", to}, {"reason", reason}});
}

void LiveObserver::on_step(const sequencer::StepEvent& e) {
  server_.publish({{"type", "step"},
                   {"step", e.index + 1},
                   {"steps", e.steps},
                   {"step_kind", e.kind},
                   {"step_name", e.name},
                   {"step_location", e.location}});
}

void LiveObserver::on_point(const sequencer::PointEvent& e) {
  // Every sensor's reading: one coverage entry each (LiveState). An engine that names none (a
  // test's event) is a one-sensor run's.
  json sensors = json::array();
  for (const auto& s : e.sensors) {
    sensors.push_back({{"sensor", s.sensor}, {"field_ut", vec3_json(s.measured_ut)}, {"rate_hz", s.rate_hz}});
  }
  if (sensors.empty()) {
    sensors.push_back({{"sensor", hardware::kSingleSensorName}, {"field_ut", vec3_json(e.measured_ut)}, {"rate_hz", e.sensor_rate_hz}});
  }
  const std::string primary = sensors.front()["sensor"];
  server_.publish({{"type", "point"},
                   {"points_done", e.points_done},
                   {"points_total", e.points_total},
                   {"eta_s", e.campaign_eta_s},
                   {"sweep", {{"name", e.sweep}, {"done", e.sweep_done}, {"total", e.sweep_total}, {"eta_s", e.sweep_eta_s}}},
                   {"supply", {{"set_a", vec3_json(e.set_a)}, {"readback_a", vec3_json(e.readback_a)}}},
                   {"sensor", {{"field_ut", vec3_json(e.measured_ut)}, {"rate_hz", e.sensor_rate_hz}}},
                   {"sensors", std::move(sensors)},
                   {"last_point",
                    {{"sweep", e.sweep}, {"point", e.point}, {"sensor", primary}, {"target_ut", vec3_json(e.target_sensor_ut)},
                     {"measured_ut", vec3_json(e.measured_ut)}}}});
}

void LiveObserver::on_reading(const sequencer::ReadingEvent& e) {
  server_.publish({{"type", "reading"}, {e.role, {{"field_ut", vec3_json(e.field_ut)}, {"rate_hz", e.rate_hz}}}});
}

void LiveObserver::on_sweep_end(const sequencer::SweepEndEvent& e) {
  server_.publish({{"type", "sweep_end"},
                   {"sweep_end", {{"name", e.sweep}, {"points", e.points}, {"measurements", e.measurements_path}}}});
}

void LiveObserver::on_playback_update(const sequencer::PlaybackEvent& e) {
  server_.publish({{"type", "playback"},
                   {"playback",
                    {{"updates_done", e.update + 1},
                     {"updates_total", e.updates_total},
                     {"t_s", e.t_s},
                     {"tracking_ut", e.tracking_ut},
                     {"tracking_rms_ut", e.tracking_rms_ut}}},
                   {"supply", {{"set_a", vec3_json(e.set_a)}, {"readback_a", vec3_json(e.readback_a)}}},
                   {"sensor", {{"field_ut", vec3_json(e.sensor_ut)}, {"rate_hz", 0.0}}},
                   {"reference", {{"field_ut", vec3_json(e.reference_ut)}, {"rate_hz", 0.0}}},
                   {"trace", {{"update", e.update}, {"target_ut", vec3_json(e.target_ut)}, {"reference_ut", vec3_json(e.reference_ut)}}}});
}

void LiveObserver::on_earth_field(const hardware::Vec3& earth_field_ut, const hardware::Vec3& sigma_ut) {
  server_.publish({{"type", "earth_field"},
                   {"earth_field", {{"field_ut", vec3_json(earth_field_ut)}, {"sigma_ut", vec3_json(sigma_ut)}, {"magnitude_ut", earth_field_ut.norm()}}}});
}

void LiveObserver::on_prompt(const std::string& kind, const std::string& text) {
  server_.publish({{"type", "prompt"}, {"prompt", {{"kind", kind}, {"text", text}}}});
}

void LiveObserver::on_prompt_answered() { server_.publish({{"type", "prompt"}, {"prompt", nullptr}}); }

void LiveObserver::on_log(const std::string& level, const std::string& line) {
  server_.publish({{"type", "log"}, {"log", {{"level", level}, {"line", line}}}});
}

json done_event(const std::string& outcome, const std::string& reason, bool has_report) {
  json e{{"type", "done"}, {"state", outcome}, {"reason", reason}, {"prompt", nullptr}};
  e["report"] = has_report ? json("/run/report.html") : json(nullptr);
  return e;
}

}  // namespace helmcal::live
