#include "app/run_inputs.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include <spdlog/fmt/fmt.h>

#include "app/resume_inputs.hpp"
#include "calibration/coil_field.hpp"
#include "session/lab_source.hpp"
#include "hardware/modbus/read_plan.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/run_folder.hpp"

namespace helmcal::app {

sequencer::LabLimits lab_limits(const hardware::LabConfig& config) {
  sequencer::LabLimits l;
  l.matrix_ut_per_a = config.coils.matrix_ut_per_a;
  l.earth_field_max_ut = config.coils.earth_field_max_ut;
  l.max_current_a = config.supply.limits.max_current_a;
  l.max_slew_a_per_s = config.supply.limits.max_slew_a_per_s;
  l.config_path = config.source_path.empty() ? "the lab config" : config.source_path;
  l.sensor_names.clear();
  for (const hardware::LabSensor& sensor : config.sensors) l.sensor_names.push_back(sensor.name);
  l.has_monitor = config.monitor.has_value();
  l.monitor_is_reference = config.monitor && config.monitor->is_reference;
  const sequencer::CampaignFigures figures = campaign_figures(config);
  l.supply = figures.supply;
  l.reference_rate_hz = figures.reference_rate_hz;
  return l;
}

sequencer::LabLimits lab_limits_reference_at_centre(const hardware::LabConfig& config) {
  sequencer::LabLimits l = lab_limits(config);
  if (l.monitor_is_reference) {
    l.has_monitor = false;
    l.monitor_is_reference = false;
  }
  return l;
}

void keep_reference_at_centre(sequencer::EngineLab& lab) {
  if (!lab.monitor_is_reference) return;
  lab.monitor = nullptr;
  lab.monitor_is_reference = false;
}

std::vector<runfolder::SensorEntry> sensor_placements(const hardware::LabConfig& config,
                                                      const sequencer::Procedure& procedure) {
  // The fixture turns the satellite, and the sensor's place with it: the budget is the worst of
  // the orientations the procedure sweeps in, at its largest sweep field.
  std::set<hardware::Orientation> orientations;
  double field_ut = 0.0;
  for (const sequencer::Step& step : procedure.steps) {
    if (const auto* sweep = std::get_if<sequencer::SweepStep>(&step.body)) {
      orientations.insert(sweep->orientation);
      field_ut = std::max(field_ut, sweep->field_ut);
    }
  }
  if (orientations.empty()) orientations.insert(hardware::Orientation::initial);
  std::vector<runfolder::SensorEntry> out;
  for (const hardware::LabSensor& sensor : config.sensors) {
    runfolder::SensorEntry e;
    e.name = sensor.name;
    e.type = hardware::to_string(sensor.kind);
    e.mounting = sensor.mounting;
    e.position_m = sensor.position_m;
    if (sensor.position_m && config.coils.geometry) {
      double worst_ppm = 0.0;
      for (const hardware::Orientation o : orientations) {
        const hardware::Vec3 coil_frame_m = hardware::rotation(o) * *sensor.position_m;
        worst_ppm = std::max(worst_ppm, calibration::field_departure_ppm(*config.coils.geometry, coil_frame_m));
      }
      e.coil_field_departure = worst_ppm * 1e-6;
      e.coil_field_error_ut = worst_ppm * 1e-6 * field_ut;
    }
    out.push_back(e);
  }
  return out;
}

std::string coil_geometry_text(const hardware::LabConfig& config) {
  if (!config.coils.geometry) return "";
  std::string text;
  for (std::size_t i = 0; i < 3; ++i) {
    const CoilAxisGeometry& a = config.coils.geometry->axes[i];
    text += fmt::format("{}{}: {} pair, {} {:.3f} m, spacing {:.3f} m", i ? "; " : "", hardware::kAxisNames[i],
                        a.shape == CoilShape::square ? "square" : "round",
                        a.shape == CoilShape::square ? "side" : "diameter", a.size_m, a.spacing_m);
  }
  return text;
}

sequencer::CampaignFigures campaign_figures(const hardware::LabConfig& config) {
  using hardware::kDefaultLink;
  const hardware::SupplyConfig& supply = config.supply;
  sequencer::CampaignFigures f;
  f.matrix_ut_per_a = config.coils.matrix_ut_per_a;
  // The sensors are sampled side by side at each point: the slowest sets the point's time.
  f.sensor_rate_hz = config.primary_sensor().rate_hz();
  for (const hardware::LabSensor& sensor : config.sensors) f.sensor_rate_hz = std::min(f.sensor_rate_hz, sensor.rate_hz());
  f.reference_rate_hz = config.reference.rate_hz;
  f.self_test_samples = config.primary_sensor().bridge.self_test_samples;
  auto& s = f.supply;
  s.max_slew_a_per_s = supply.limits.max_slew_a_per_s;
  s.ramp_step_s = std::chrono::duration<double>(supply.ramp_step).count();
  s.poll_interval_s = std::chrono::duration<double>(supply.poll_interval).count();
  s.readback_settle_s = std::chrono::duration<double>(supply.readback_settle).count();
  s.link_min_interval_s.clear();
  s.link_keys.clear();
  std::map<std::string, int> index;
  auto link_index = [&](const std::string& named) {
    const std::string name = named.empty() ? kDefaultLink : named;
    if (auto it = index.find(name); it != index.end()) return it->second;
    const double rate = hardware::link_config(supply, name).max_requests_per_s;
    s.link_min_interval_s.push_back(rate > 0 ? 1.0 / rate : 0.0);
    // The key as the config has it: supply.link, or supply.links.<name> (a preset's links are
    // overridden there too).
    s.link_keys.push_back((name == kDefaultLink ? std::string("supply.link") : "supply.links." + name) +
                          ".max_requests_per_s");
    return index[name] = static_cast<int>(s.link_min_interval_s.size()) - 1;
  };
  std::map<std::tuple<std::string, int, int, int>, int> enables;  // one physical register: its group
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& ch = supply.channels[i];
    const auto effective = [&](const hardware::RegisterRef& r) {
      return std::tuple<std::string, int, int, int>{r.link.empty() ? (ch.link.empty() ? kDefaultLink : ch.link) : r.link,
                                                    r.unit_id < 0 ? ch.unit_id : r.unit_id, static_cast<int>(r.table),
                                                    r.address};
    };
    const auto enable = effective(ch.output_enable.ref);
    s.enable_link[i] = link_index(std::get<0>(enable));
    s.enable_group[i] = enables.emplace(enable, static_cast<int>(enables.size())).first->second;
    if (ch.polarity) s.polarity_link[i] = link_index(std::get<0>(effective(ch.polarity->ref)));
    const std::string& rb_link = ch.readback.ref.link.empty() ? ch.link : ch.readback.ref.link;
    s.channel_link[i] = link_index(rb_link);
  }
  // The reads of one poll and the statuses read on their own, as the driver plans them.
  const hardware::SupplyConfig resolved = hardware::resolve_registers(supply);
  const hardware::ReadPlan plan = hardware::read_plan(resolved);
  for (const hardware::ReadBlock& b : plan.blocks) {
    sequencer::SupplyFigures::ReadBlock rb;
    rb.link = link_index(b.start.link);
    for (int i : b.readbacks) rb.channels[static_cast<std::size_t>(i)] = true;
    rb.statuses = static_cast<int>(b.statuses.size());
    s.readback_blocks.push_back(rb);
  }
  for (int i : plan.separate_statuses) {
    s.status_links.push_back(link_index(resolved.channels[static_cast<std::size_t>(i)].status->ref.link));
  }
  return f;
}

std::string predicted_text(const sequencer::Procedure& procedure, const hardware::LabConfig& config) {
  const sequencer::CampaignEstimate e = sequencer::estimate_campaign(procedure, campaign_figures(config));
  return fmt::format("predicted {}{}", sequencer::duration_text(e.total_s),
                     e.prompts > 0 ? fmt::format(" (operator prompts excluded: {})", e.prompts) : std::string());
}

void load_lab_inputs(RunInputs& in, const std::optional<std::string>& config_path, const std::string& resume_dir,
                     const std::string& command) {
  if (config_path || resume_dir.empty()) {
    in.config_path = config_path ? *config_path : session::default_lab_config_path();
  } else {
    const ResumedConfig c = config_from_copy(read_run_folder_copies(resume_dir, command));
    in.config_path = c.path;
    in.config_origin = c.origin;
  }
  in.config_text = sequencer::read_text_file(in.config_path, "lab config");
  in.config = hardware::load_lab_config(in.config_path, in.config_origin);
  // The simulated lab this process would start (session::LabSource) is input too, checked before the
  // run folder exists.
  if (in.config.simulation && in.config.simulation.IsMap() && !in.config.simulation_control) {
    sim::check_simulated_lab(in.config);
  }
}

RunInputs load_and_validate(const std::string& procedure_path, const std::optional<std::string>& config_path) {
  RunInputs in;
  in.procedure = sequencer::load_procedure(procedure_path);
  load_lab_inputs(in, config_path);
  sequencer::check_physics(in.procedure, lab_limits(in.config));
  return in;
}

RunInputs load_and_validate_resume(const std::string& run_dir, const std::optional<std::string>& procedure_path,
                                   const std::optional<std::string>& config_path) {
  RunInputs in;
  in.procedure = procedure_path ? sequencer::load_procedure(*procedure_path)
                                : procedure_from_copy(read_run_folder_copies(run_dir, "run"));
  load_lab_inputs(in, config_path, run_dir);
  sequencer::check_physics(in.procedure, lab_limits(in.config));
  return in;
}

}  // namespace helmcal::app
