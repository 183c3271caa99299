#include "sequencer/procedure.hpp"

#include <Eigen/LU>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "calibration/earth_field.hpp"
#include "common/yaml_error.hpp"
#include "sequencer/yaml_fields.hpp"

namespace helmcal::sequencer {

namespace {

constexpr const char* kStepKinds = "check, earth_field, prompt, sweep, self_test, combine, calibrate, zero, wait";

Millis seconds_to_ms(double s) { return Millis(static_cast<long>(s * 1000.0 + 0.5)); }

Orientation orientation_or_throw(YamlFields& f, const char* key) {
  auto text = f.choice(key, {"initial", "z180", "y180", "x180"});
  if (!text) throw f.error_at(f.node(key), std::string(key) + " needs a value: initial, z180, y180 or x180");
  return *hardware::parse_orientation(*text);
}

StepBody parse_earth_field(YamlFields& f) {
  EarthFieldStep s;
  if (auto v = f.positive("current_a")) s.current_a = *v;
  if (auto v = f.integer("samples", 1)) s.samples = static_cast<int>(*v);
  if (auto v = f.non_negative("settle_s")) s.settle = seconds_to_ms(*v);
  if (auto v = f.vec3_list("verify_ut")) s.verify_ut = *v;
  if (auto v = f.positive("max_error_ut")) s.max_error_ut = *v;
  if (auto v = f.positive("matrix_tolerance")) s.matrix_tolerance = *v;
  if (auto v = f.positive("max_cross_coupling")) s.max_cross_coupling = *v;
  if (auto v = f.choice("matrix", {"estimated", "configured"})) s.use_estimated_matrix = *v == "estimated";
  if (auto v = f.choice("on_check_failure", {"fail", "warn"})) s.fail_on_check = *v == "fail";
  return s;
}

StepBody parse_prompt(YamlFields& f, const YAML::Node& where) {
  PromptStep s;
  auto message = f.text("message");
  if (!message || message->empty()) {
    throw f.error_at(where, "prompt: missing 'message' (the instruction the operator reads)");
  }
  s.message = *message;
  if (f.node("orientation")) s.orientation = orientation_or_throw(f, "orientation");
  return s;
}

StepBody parse_sweep(YamlFields& f, const YAML::Node& where) {
  SweepStep s;
  if (f.node("orientation")) s.orientation = orientation_or_throw(f, "orientation");
  if (auto v = f.integer("points", 1)) s.points = static_cast<int>(*v);
  if (auto v = f.positive("field_ut")) s.field_ut = *v;
  if (auto v = f.integer("samples", 1)) s.samples = static_cast<int>(*v);
  if (auto v = f.non_negative("settle_s")) s.settle = seconds_to_ms(*v);
  if (auto v = f.positive("sample_timeout_s")) s.sample_timeout = seconds_to_ms(*v);
  if (auto v = f.choice("distribution", {"equal_area", "uniform_random"})) {
    s.distribution = *v == "equal_area" ? PointDistribution::equal_area : PointDistribution::uniform_random;
  }
  if (auto v = f.integer("seed", 0)) s.seed = static_cast<std::uint64_t>(*v);
  if (auto v = f.choice("order", {"nearest_neighbour", "index"})) s.nearest_neighbour_order = *v == "nearest_neighbour";
  // `flip` is optional and redundant with the orientation; when given it must agree, so a typo in
  // either cannot silently sweep the wrong currents.
  if (auto flips = f.text_list("flip")) {
    std::set<std::string> got(flips->begin(), flips->end());
    const Mat3 r = hardware::rotation(s.orientation);
    std::set<std::string> want;
    for (int i = 0; i < 3; ++i) {
      if (r(i, i) < 0) want.insert(hardware::kAxisNames[i]);
    }
    for (const auto& axis : got) {
      if (axis != "x" && axis != "y" && axis != "z") {
        throw f.error_at(f.node("flip"), "sweep.flip: unknown axis '" + axis + "' (allowed: x, y, z)");
      }
    }
    if (got != want) {
      std::string w;
      for (const auto& a : want) w += (w.empty() ? "" : ", ") + a;
      throw f.error_at(f.node("flip"), "sweep.flip does not match orientation " +
                                           std::string(hardware::to_string(s.orientation)) + ", which flips [" + w +
                                           "]: fix the flip list or the orientation");
    }
  }
  (void)where;
  return s;
}

StepBody parse_combine(YamlFields& f) {
  CombineStep s;
  if (auto v = f.choice("use", {"three_orientation_average", "four_orientation_average"})) {
    s.use = *v == "three_orientation_average" ? CombineMethod::three_orientation_average
                                              : CombineMethod::four_orientation_average;
  }
  if (auto v = f.boolean("joint_fit")) s.joint_fit = *v;
  return s;
}

StepBody parse_calibrate(YamlFields& f) {
  CalibrateStep s;
  if (auto v = f.choice("solver", {"lm", "sgd"})) s.solver = *v;
  if (auto v = f.positive("learning_rate")) s.learning_rate = *v;
  if (auto v = f.integer("max_epochs", 1)) s.max_epochs = static_cast<int>(*v);
  if (auto v = f.integer("max_iterations", 1)) s.max_iterations = static_cast<int>(*v);
  if (auto v = f.integer("seed", 0)) s.seed = static_cast<std::uint64_t>(*v);
  if (auto v = f.boolean("huber")) s.huber = *v;
  if (auto v = f.positive("huber_k")) s.huber_k = *v;
  if (auto v = f.positive("noise_ut")) s.noise_ut = *v;
  return s;
}

StepBody parse_wait(YamlFields& f, const YAML::Node& where) {
  WaitStep s;
  auto d = f.non_negative("duration_s");
  if (!d) throw f.error_at(where, "wait: missing 'duration_s' (seconds to wait)");
  s.duration = seconds_to_ms(*d);
  if (auto v = f.text("reason")) s.reason = *v;
  return s;
}

Step parse_step(const std::string& file, const YAML::Node& item) {
  std::string kind;
  YAML::Node params;
  if (item.IsScalar()) {
    kind = item.Scalar();
  } else if (item.IsMap() && item.size() == 1) {
    kind = item.begin()->first.Scalar();
    params = item.begin()->second;
  } else {
    throw yaml_error(file, item, std::string("a step must be a step name or a mapping with one step name (") +
                                     kStepKinds + ")");
  }
  Step step{kind, yaml_location(file, item), CheckStep{}};
  const YAML::Node where = item.IsMap() ? item.begin()->first : item;
  auto fields = [&](std::initializer_list<const char*> allowed) { return YamlFields(file, params, kind, allowed); };
  if (kind == "check") {
    fields({});
    step.body = CheckStep{};
  } else if (kind == "earth_field") {
    auto f = fields({"current_a", "samples", "settle_s", "verify_ut", "max_error_ut", "matrix_tolerance",
                     "max_cross_coupling", "matrix", "on_check_failure"});
    step.body = parse_earth_field(f);
  } else if (kind == "prompt") {
    auto f = fields({"message", "orientation"});
    step.body = parse_prompt(f, where);
  } else if (kind == "sweep") {
    auto f = fields({"orientation", "flip", "points", "field_ut", "samples", "settle_s", "sample_timeout_s",
                     "distribution", "seed", "order"});
    step.body = parse_sweep(f, where);
  } else if (kind == "self_test") {
    auto f = fields({"required"});
    SelfTestStep s;
    if (auto v = f.boolean("required")) s.required = *v;
    step.body = s;
  } else if (kind == "combine") {
    auto f = fields({"use", "joint_fit"});
    step.body = parse_combine(f);
  } else if (kind == "calibrate") {
    auto f = fields({"solver", "learning_rate", "max_epochs", "max_iterations", "seed", "huber", "huber_k",
                     "noise_ut"});
    step.body = parse_calibrate(f);
  } else if (kind == "zero") {
    fields({});
    step.body = ZeroStep{};
  } else if (kind == "wait") {
    auto f = fields({"duration_s", "reason"});
    step.body = parse_wait(f, where);
  } else {
    throw yaml_error(file, where, "unknown step '" + kind + "' (allowed: " + kStepKinds + ")");
  }
  return step;
}

// Order rules that keep a run meaningful: what each step needs from the ones before it.
void check_order(const Procedure& p, const std::string& file, const std::vector<YAML::Node>& nodes) {
  Orientation fixture = Orientation::initial;
  bool have_earth_field = false;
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
        throw yaml_error(file, node, "sweep needs an earth_field step before it (the currents compensate the "
                                     "estimated Earth field)");
      }
      if (sweep->orientation != fixture) {
        throw yaml_error(file, node, "sweep asks for orientation " + o + " but the fixture is " +
                                         std::string(hardware::to_string(fixture)) +
                                         ": add a prompt with 'orientation: " + o + "' before it");
      }
      if (!swept.insert(sweep->orientation).second) {
        throw yaml_error(file, node, "orientation " + o + " is swept twice: each orientation is swept once");
      }
    } else if (const auto* combine = std::get_if<CombineStep>(&step.body)) {
      std::vector<Orientation> need{Orientation::initial, Orientation::z180, Orientation::y180};
      if (combine->use == CombineMethod::four_orientation_average) need.push_back(Orientation::x180);
      for (Orientation o : need) {
        if (!swept.count(o)) {
          throw yaml_error(file, node, "combine (use: " + std::string(to_string(combine->use)) +
                                           ") needs a sweep in orientation " + std::string(hardware::to_string(o)) +
                                           " before it");
        }
      }
      combined = true;
    } else if (std::holds_alternative<CalibrateStep>(step.body)) {
      if (!combined && swept.empty()) {
        throw yaml_error(file, node, "calibrate needs a sweep (or a combine) before it: there is no data yet");
      }
    }
  }
}

}  // namespace

std::string_view to_string(CombineMethod m) {
  return m == CombineMethod::three_orientation_average ? "three_orientation_average" : "four_orientation_average";
}

std::string_view to_string(PointDistribution d) {
  return d == PointDistribution::equal_area ? "equal_area" : "uniform_random";
}

namespace {
Procedure parse_procedure_fields(const std::string& text, const std::string& file);
}

Procedure parse_procedure(const std::string& text, const std::string& file) {
  try {
    return parse_procedure_fields(text, file);
  } catch (const YAML::Exception& e) {
    // A backstop: every field reader reports its own location, but no yaml-cpp error may reach the
    // operator as a job failure.
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg + "; see docs/procedures.md");
  }
}

namespace {
Procedure parse_procedure_fields(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": not valid YAML: " + e.msg);
  }
  Procedure p;
  p.source_path = file;
  p.text = text;
  if (!root.IsMap()) throw InputError(file + ": a procedure is a mapping with 'metadata' and 'steps'");
  YamlFields top(file, root, "procedure", {"metadata", "steps"});
  YamlFields meta(file, root["metadata"], "metadata", {"name", "satellite", "sensor", "operator"});
  auto name = meta.text("name");
  if (!name || name->empty()) {
    throw yaml_error(file, root["metadata"] ? root["metadata"] : root,
                     "metadata: missing 'name' (it names the run folder)");
  }
  for (char c : *name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      throw yaml_error(file, root["metadata"]["name"],
                       "metadata.name may use letters, digits, '-', '_' and '.' only (it names the run folder)");
    }
  }
  p.metadata.name = *name;
  p.metadata.satellite = meta.text("satellite").value_or("");
  p.metadata.sensor = meta.text("sensor").value_or("");
  p.metadata.operator_name = meta.text("operator").value_or("");

  const YAML::Node steps = root["steps"];
  if (!steps || steps.IsNull()) throw InputError(file + ": missing 'steps' (the list of steps to run)");
  if (!steps.IsSequence() || steps.size() == 0) throw yaml_error(file, steps, "steps must be a non-empty list");
  std::vector<YAML::Node> nodes;
  for (const auto& item : steps) {
    p.steps.push_back(parse_step(file, item));
    nodes.push_back(item);
  }
  check_order(p, file, nodes);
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

void check_physics(const Procedure& p, const LabLimits& limits) {
  const Mat3& k = limits.matrix_ut_per_a;
  if (!k.allFinite() || std::abs(k.determinant()) < 1e-9) {
    throw InputError(limits.config_path + ": coils.matrix_ut_per_a is singular: the coils cannot make every field");
  }
  const Mat3 inv = k.inverse();
  auto over = [&](const Step& step, const std::string& what, const Vec3& need_a) {
    for (int j = 0; j < 3; ++j) {
      if (need_a(j) > limits.max_current_a) {
        std::ostringstream msg;
        msg.precision(4);
        msg << step.location << ": " << step.kind << ": " << what << " needs up to " << need_a(j) << " A on axis "
            << hardware::kAxisNames[j] << " with an ambient field up to " << limits.earth_field_max_ut
            << " uT, but the supply allows " << limits.max_current_a << " A (" << limits.config_path
            << "): lower the field or the current";
        throw InputError(msg.str());
      }
    }
  };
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
    }
  }
}

}  // namespace helmcal::sequencer
