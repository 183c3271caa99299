#include "sequencer/procedure.hpp"

#include <limits>

#include "playback/profile.hpp"
#include "playback/profile_check.hpp"
#include "sequencer/playback_calibration.hpp"
#include "sequencer/playback_pace.hpp"

#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "calibration/earth_field.hpp"
#include "sequencer/step_registry.hpp"

namespace helmcal::sequencer {

namespace {

Step parse_step(const std::string& file, const YAML::Node& item) {
  std::string kind;
  YAML::Node params;
  if (item.IsScalar()) {
    kind = item.Scalar();
  } else if (item.IsMap() && item.size() == 1 && item.begin()->first.IsScalar()) {
    kind = item.begin()->first.Scalar();
    params = item.begin()->second;
  } else {
    throw yaml::error(file, item,
                      fmt::format("a step must be a step name or a mapping with one step name ({})", step_names()));
  }
  const YAML::Node where = item.IsMap() ? item.begin()->first : item;
  for (const StepKind& k : kStepTable) {
    if (k.name == kind) return Step{yaml::location(file, item), k.parse(StepInput{file, params, where, k.name})};
  }
  throw yaml::error(file, where, fmt::format("unknown step '{}' (allowed: {})", kind, step_names()));
}

// Order rules that keep a run meaningful: what each step needs from the ones before it.
void check_order(const Procedure& p, const std::string& file, const std::vector<YAML::Node>& nodes,
                 bool earth_field_given) {
  Orientation fixture = Orientation::initial;
  bool have_earth_field = earth_field_given;
  std::set<Orientation> swept;
  bool combined = false;
  for (std::size_t i = 0; i < p.steps.size(); ++i) {
    const Step& step = p.steps[i];
    const YAML::Node& node = nodes[i];
    if (const auto* prompt = std::get_if<PromptStep>(&step.body)) {
      if (prompt->orientation) fixture = *prompt->orientation;
    } else if (std::holds_alternative<EarthFieldStep>(step.body)) {
      have_earth_field = true;
    } else if (const auto* sweep = std::get_if<SweepStep>(&step.body)) {
      const std::string o(hardware::to_string(sweep->orientation));
      if (!have_earth_field) {
        throw yaml::error(file, node, "sweep needs an earth_field step before it (the currents compensate the "
                                     "estimated Earth field)");
      }
      if (sweep->orientation != fixture) {
        throw yaml::error(file, node, "sweep asks for orientation " + o + " but the fixture is " +
                                         std::string(hardware::to_string(fixture)) +
                                         ": add a prompt with 'orientation: " + o + "' before it");
      }
      if (!swept.insert(sweep->orientation).second) {
        throw yaml::error(file, node, "orientation " + o + " is swept twice: each orientation is swept once");
      }
    } else if (const auto* play = std::get_if<PlaybackStep>(&step.body)) {
      if (!have_earth_field) {
        throw yaml::error(file, node, "playback needs an earth_field step before it (the currents compensate the "
                                     "estimated Earth field)");
      }
      if (play->orientation != fixture) {
        const std::string o(hardware::to_string(play->orientation));
        throw yaml::error(file, node, "playback asks for orientation " + o + " but the fixture is " +
                                         std::string(hardware::to_string(fixture)) +
                                         ": add a prompt with 'orientation: " + o + "' before it");
      }
    } else if (const auto* combine = std::get_if<CombineStep>(&step.body)) {
      std::vector<Orientation> need{Orientation::initial, Orientation::z180, Orientation::y180};
      if (combine->use == CombineMethod::four_orientation_average) need.push_back(Orientation::x180);
      for (Orientation o : need) {
        if (!swept.count(o)) {
          throw yaml::error(file, node, "combine (use: " + std::string(to_string(combine->use)) +
                                           ") needs a sweep in orientation " + std::string(hardware::to_string(o)) +
                                           " before it");
        }
      }
      combined = true;
    } else if (std::holds_alternative<CalibrateStep>(step.body)) {
      if (!combined && swept.empty()) {
        throw yaml::error(file, node, "calibrate needs a sweep (or a combine) before it: there is no data yet");
      }
    }
  }
}

}  // namespace

std::string Step::kind() const { return std::string(kStepTable[body.index()].name); }

std::string_view to_string(CombineMethod m) {
  return m == CombineMethod::three_orientation_average ? "three_orientation_average" : "four_orientation_average";
}

std::string_view to_string(PointDistribution d) {
  return d == PointDistribution::equal_area ? "equal_area" : "uniform_random";
}

namespace {
Procedure parse_procedure_fields(const std::string& text, const std::string& file, bool earth_field_given);
}

Procedure parse_procedure(const std::string& text, const std::string& file, bool earth_field_given) {
  try {
    return parse_procedure_fields(text, file, earth_field_given);
  } catch (const YAML::Exception& e) {
    // A backstop: every field reader reports its own location, but no yaml-cpp error may reach the
    // operator as a job failure.
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg + "; see docs/procedures.md");
  }
}

namespace {
// `sensors: {adcs: {}, boom: {optional: true}}`, or a list of names when none is optional.
std::vector<ProcedureSensor> parse_procedure_sensors(const std::string& file, const YAML::Node& node) {
  std::vector<ProcedureSensor> out;
  const auto add = [&](const YAML::Node& key, bool optional) {
    const std::string name = yaml::as_text(file, key, "a sensor's name");
    for (const ProcedureSensor& s : out) {
      if (s.name == name) throw yaml::error(file, key, "sensor '" + name + "' is named twice in sensors:");
    }
    out.push_back({name, optional, yaml::location(file, key)});
  };
  if (node.IsSequence()) {
    for (const auto& item : node) add(item, false);
  } else if (node.IsMap()) {
    for (const auto& kv : node) {
      bool optional = false;
      if (kv.second && !kv.second.IsNull()) {
        const yaml::Section entry(file, kv.second, "sensors." + kv.first.Scalar(), {"optional"});
        entry.read("optional", optional);
      }
      add(kv.first, optional);
    }
  } else {
    throw yaml::error(file, node, "sensors must list the lab's sensors to calibrate, e.g. sensors: {adcs: {}, "
                                  "boom: {optional: true}}");
  }
  if (out.empty()) throw yaml::error(file, node, "sensors: names no sensor; leave it out to calibrate every sensor");
  if (out.front().optional) {
    throw yaml::error(file, node, "the first sensor (" + out.front().name + ") is the primary, whose calibration is "
                                  "the run's calibration.json: it cannot be optional; list a required sensor first");
  }
  return out;
}

Procedure parse_procedure_fields(const std::string& text, const std::string& file, bool earth_field_given) {
  const YAML::Node root = yaml::parse_text(text, file);
  Procedure p;
  p.source_path = file;
  p.text = text;
  if (!root.IsMap()) throw InputError(file + ": a procedure is a mapping with 'metadata' and 'steps'");
  const yaml::Section top(file, root, "", {"metadata", "sensors", "ambient", "steps"});
  const yaml::Section meta(file, top.get("metadata"), "metadata", {"name", "satellite", "sensor", "operator"});
  auto name = meta.text("name");
  if (!name || name->empty()) {
    throw yaml::error(file, top.has("metadata") ? top.get("metadata") : root,
                      "metadata: missing 'name' (it names the run folder)");
  }
  for (char c : *name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      throw yaml::error(file, meta.get("name"),
                       "metadata.name may use letters, digits, '-', '_' and '.' only (it names the run folder)");
    }
  }
  p.metadata.name = *name;
  p.metadata.satellite = meta.text("satellite").value_or("");
  p.metadata.sensor = meta.text("sensor").value_or("");
  p.metadata.operator_name = meta.text("operator").value_or("");
  if (top.has("sensors")) p.sensors = parse_procedure_sensors(file, top.get("sensors"));
  if (top.has("ambient")) {
    p.ambient = parse_ambient_policy(file, top.get("ambient"));
    p.ambient_location = yaml::location(file, top.get("ambient"));
  }

  const YAML::Node steps = top.get("steps");
  if (!steps || steps.IsNull()) throw InputError(file + ": missing 'steps' (the list of steps to run)");
  if (!steps.IsSequence() || steps.size() == 0) throw yaml::error(file, steps, "steps must be a non-empty list");
  std::vector<YAML::Node> nodes;
  for (const auto& item : steps) {
    p.steps.push_back(parse_step(file, item));
    nodes.push_back(item);
  }
  check_order(p, file, nodes, earth_field_given);
  return p;
}
}  // namespace

Procedure load_procedure(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the procedure file (check the path)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_procedure(text.str(), path);
}

namespace {
// With `monitor: {use: reference}` the first earth_field step moves the reference to the monitor's
// place for the rest of the campaign. A step that reads the reference as the field at the centre
// would then read it elsewhere: refused here rather than brought back with a prompt, since moving
// it back would lose the monitor's place (and its K_m) for every sweep after.
void check_reference_left_at_monitor(const Procedure& p, const LabLimits& limits) {
  if (!limits.monitor_is_reference) return;
  const Step* moved = nullptr;
  for (const Step& step : p.steps) {
    const bool earth_field = std::holds_alternative<EarthFieldStep>(step.body);
    const bool playback = std::holds_alternative<PlaybackStep>(step.body);
    if (moved && earth_field) {
      throw InputError(step.location + ": a second earth_field: on this lab the monitor is the reference "
                       "magnetometer (monitor: use: reference in " + limits.config_path + "), which the earth_field "
                       "step at " + moved->location + " leaves at its monitoring place, and an earth_field step "
                       "measures E and K with the reference at the coil centre: keep one earth_field step, or give "
                       "the lab a separate monitor magnetometer (docs/ambient.md)");
    }
    if (moved && playback) {
      throw InputError(step.location + ": playback after the earth_field step at " + moved->location +
                       ": on this lab the monitor is the reference magnetometer (monitor: use: reference in " +
                       limits.config_path + "), which that step leaves at its monitoring place, and a playback "
                       "reads the reference as the field at the coil centre: play the profile with `helmcal play` "
                       "(it keeps the reference at the centre on such a lab), or give the lab a separate monitor "
                       "magnetometer (docs/ambient.md)");
    }
    if (earth_field && !moved) moved = &step;
  }
}
}  // namespace

void check_physics(const Procedure& p, const LabLimits& limits) {
  const Mat3& k = limits.matrix_ut_per_a;
  if (!k.allFinite() || std::abs(k.determinant()) < 1e-9) {
    throw InputError(limits.config_path + ": coils.matrix_ut_per_a is singular: the coils cannot make every field");
  }
  for (const ProcedureSensor& s : p.sensors) {
    if (std::find(limits.sensor_names.begin(), limits.sensor_names.end(), s.name) != limits.sensor_names.end()) continue;
    std::string names;
    for (const std::string& n : limits.sensor_names) names += (names.empty() ? "" : ", ") + n;
    throw InputError(s.location + ": sensor '" + s.name + "' is not a sensor of the lab (" + limits.config_path +
                     " has: " + names + "); name one of those, or add it to the lab config's sensors:");
  }
  if (p.ambient.mode != AmbientPolicy::Mode::off && !p.ambient_location.empty() && !limits.has_monitor) {
    throw InputError(p.ambient_location + ": ambient: " + to_string(p.ambient.mode) + " needs a monitor magnetometer, and " + limits.config_path +
                     " has none: add its monitor: section (docs/lab-config.md), or remove ambient:");
  }
  const Mat3 inv = k.inverse();
  auto over = [&](const Step& step, const std::string& what, const Vec3& need_a) {
    for (int j = 0; j < 3; ++j) {
      if (need_a(j) > limits.max_current_a) {
        std::ostringstream msg;
        msg.precision(4);
        msg << step.location << ": " << step.kind() << ": " << what << " needs up to " << need_a(j) << " A on axis "
            << hardware::kAxisNames[j] << " with an ambient field up to " << limits.earth_field_max_ut
            << " uT, but the supply allows " << limits.max_current_a << " A (supply.limits.max_current_a in "
            << limits.config_path << "): lower the field or the current, or raise the limit if the coils and "
            << "the supply are rated for more";
        throw InputError(msg.str());
      }
    }
  };
  check_reference_left_at_monitor(p, limits);
  for (const Step& step : p.steps) {
    if (const auto* ef = std::get_if<EarthFieldStep>(&step.body)) {
      over(step, "current_a", Vec3::Constant(ef->current_a));
      for (const Vec3& v : ef->verify_ut) {
        over(step, "a verify_ut vector", calibration::worst_case_currents_a(k, v, limits.earth_field_max_ut));
      }
    } else if (const auto* sweep = std::get_if<SweepStep>(&step.body)) {
      // Bound over every direction of the sphere: with hundreds of points one lies close to the
      // worst direction anyway, and the bound does not depend on how points are drawn.
      Vec3 need;
      for (int j = 0; j < 3; ++j) need(j) = inv.row(j).norm() * (sweep->field_ut + limits.earth_field_max_ut);
      std::ostringstream what;
      what << "a " << sweep->field_ut << " uT sweep";
      over(step, what.str(), need);
    } else if (const auto* play = std::get_if<PlaybackStep>(&step.body)) {
      // The whole profile, before anything moves: the first sample that fails names its line.
      playback::SupplyEnvelope supply;
      supply.coil_matrix_ut_per_a = k;
      supply.max_current_a = limits.max_current_a;
      supply.max_slew_a_per_s =
          limits.max_slew_a_per_s > 0 ? limits.max_slew_a_per_s : std::numeric_limits<double>::infinity();
      supply.config_path = limits.config_path;
      const playback::Profile profile = playback::read_profile_csv(play->profile);
      playback::check_profile(profile, supply,
                              {.earth_field_ut = std::nullopt, .earth_field_max_ut = limits.earth_field_max_ut},
                              {.speed = play->speed, .fixture_to_coil = hardware::rotation(play->orientation)});
      // The schedule against what the lab's driver needs per update: the Earth field is not known
      // yet, so the relays' flips are those of the profile's own sign changes.
      if (limits.supply) {
        check_playback_pace(playback_plan(profile, play->loop, play->speed, k, hardware::rotation(play->orientation),
                                          Vec3::Zero()),
                            *limits.supply, limits.reference_rate_hz, limits.config_path);
      }
      // The calibration to check in the loop: refused here, before anything moves, when it is
      // missing, unreadable or rejected.
      if (!play->calibration.empty()) read_playback_calibration(play->calibration);
    }
  }
}

}  // namespace helmcal::sequencer
