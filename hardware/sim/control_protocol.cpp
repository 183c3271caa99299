#include "hardware/sim/control_protocol.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>
#include <vector>

#include "common/version.hpp"

namespace helmcal::sim {

namespace {


const char* kHelp =
    "commands: ping | help | orient initial|z180|y180|x180 | orientation? | supply? | relays? | field? [NAME] | "
    "ambient? | reference_at X,Y,Z | reference_at? | faults? "
    "| fault modbus [drop=P] [late=P] [late_ms=N] [exception=P] | fault modbus close "
    "| fault supply trip=BIT | fault sensor|sensor:NAME|reference [garbage=P] [partial=P] [stall=on|off] "
    "[unplug|replug] [overflow=on|off] | links? | fault link NAME [drop=P] [late=P] [late_ms=N] [exception=P] "
    "[unplug|replug] [model=ID] | fault clear";

// A bad request: its text becomes the "error ..." reply.
struct Refusal {
  std::string reason;
};

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> words;
  std::istringstream in{std::string(line)};
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

std::string reply_number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

std::string vec(const hardware::Vec3& v) {
  std::ostringstream out;
  out.precision(9);
  out << v(0) << ',' << v(1) << ',' << v(2);
  return out.str();
}

double probability(const std::string& key, const std::string& text) {
  double v = 0.0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !(v >= 0.0 && v <= 1.0)) {
    throw Refusal{key + " must be a probability between 0 and 1 (got '" + text + "')"};
  }
  return v;
}

// "x,y,z" in metres from the coil centre; a place inside the cage's reach (a few metres at most).
hardware::Vec3 place_m(const std::string& text) {
  hardware::Vec3 p;
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  in >> p(0) >> comma1 >> p(1) >> comma2 >> p(2);
  if (!in || comma1 != ',' || comma2 != ',' || !in.eof()) {
    throw Refusal{"reference_at needs a place as x,y,z in metres from the coil centre (got '" + text + "')"};
  }
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 10.0) {
    throw Refusal{"reference_at: the place must be within 10 m of the coil centre (got '" + text + "')"};
  }
  return p;
}

int integer(const std::string& key, const std::string& text, int lo, int hi) {
  int v = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || v < lo || v > hi) {
    throw Refusal{key + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                  " (got '" + text + "')"};
  }
  return v;
}

bool on_off(const std::string& key, const std::string& text) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw Refusal{key + " must be on or off (got '" + text + "')"};
}

std::pair<std::string, std::string> key_value(const std::string& word) {
  const auto eq = word.find('=');
  if (eq == std::string::npos) return {word, {}};
  return {word.substr(0, eq), word.substr(eq + 1)};
}

std::string fault_modbus(ControlTarget& t, const std::vector<std::string>& w) {
  if (w.size() == 3 && w[2] == "close") {
    t.close_modbus_connections();
    return "ok modbus connections closed";
  }
  if (w.size() < 3) throw Refusal{"fault modbus needs drop=P, late=P, late_ms=N, exception=P or close"};
  SimModbusFaults f = t.modbus_faults();
  for (std::size_t i = 2; i < w.size(); ++i) {
    const auto [key, value] = key_value(w[i]);
    if (key == "drop") f.drop_probability = probability(key, value);
    else if (key == "late") f.late_probability = probability(key, value);
    else if (key == "late_ms") f.late_ms = integer(key, value, 0, 60000);
    else if (key == "exception") f.exception_probability = probability(key, value);
    else throw Refusal{"unknown modbus fault '" + w[i] + "'; use drop=P late=P late_ms=N exception=P or close"};
  }
  t.set_modbus_faults(f);
  return "ok modbus " + describe(f);
}

std::string describe_link(const std::string& name, const LinkFaultState& f) {
  return name + ": " + describe(f.modbus) + " unplugged=" + (f.unplugged ? "yes" : "no") +
         (f.model_id > 0 ? " model=" + std::to_string(f.model_id) : std::string());
}

// One link of a supply with one unit per link: its Modbus faults, unplugged, another model.
std::string fault_link(ControlTarget& t, const std::vector<std::string>& w) {
  const auto links = t.supply_links();
  if (links.empty()) throw Refusal{"fault link needs a supply with one unit per link (simulation.supply.topology: per_axis)"};
  std::string names;
  for (const auto& l : links) names += (names.empty() ? "" : ", ") + l;
  if (w.size() < 4 || std::find(links.begin(), links.end(), w[2]) == links.end()) {
    throw Refusal{"fault link needs a link name (" + names + ") and drop=P, late=P, late_ms=N, exception=P, unplug, "
                  "replug or model=ID"};
  }
  const std::string& link = w[2];
  LinkFaultState f = t.link_faults(link);
  for (std::size_t i = 3; i < w.size(); ++i) {
    const auto [key, value] = key_value(w[i]);
    if (key == "drop") f.modbus.drop_probability = probability(key, value);
    else if (key == "late") f.modbus.late_probability = probability(key, value);
    else if (key == "late_ms") f.modbus.late_ms = integer(key, value, 0, 60000);
    else if (key == "exception") f.modbus.exception_probability = probability(key, value);
    else if (key == "model" && f.model_id > 0) f.model_id = integer(key, value, 1, 65535);
    else if (key == "model") throw Refusal{"link " + link + " is the relay board: it has no model id"};
    else if (w[i] == "unplug") f.unplugged = true;
    else if (w[i] == "replug") f.unplugged = false;
    else throw Refusal{"unknown link fault '" + w[i] + "'; use drop=P late=P late_ms=N exception=P unplug replug model=ID"};
  }
  t.set_link_faults(link, f);
  return "ok link " + describe_link(link, f);
}

// `sensor_name` empty: the device itself; else the lab's sensor of that name (`sensor:NAME`).
std::string fault_serial(ControlTarget& t, SerialDevice device, const std::vector<std::string>& w,
                         const std::string& sensor_name = {}) {
  if (w.size() < 3) throw Refusal{"fault " + w[1] + " needs garbage=P, partial=P, stall=on|off, unplug, replug or overflow=on|off"};
  SerialFaultState f = sensor_name.empty() ? t.serial_faults(device) : t.named_sensor_faults(sensor_name);
  for (std::size_t i = 2; i < w.size(); ++i) {
    const auto [key, value] = key_value(w[i]);
    if (key == "garbage") f.garbage_probability = probability(key, value);
    else if (key == "partial") f.partial_probability = probability(key, value);
    else if (key == "stall") f.stalled = on_off(key, value);
    else if (key == "overflow") f.overflow = on_off(key, value);
    else if (w[i] == "unplug") f.unplugged = true;
    else if (w[i] == "replug") f.unplugged = false;
    else throw Refusal{"unknown serial fault '" + w[i] + "'; use garbage=P partial=P stall=on|off unplug replug overflow=on|off"};
  }
  if (sensor_name.empty()) t.set_serial_faults(device, f);
  else t.set_named_sensor_faults(sensor_name, f);
  return "ok " + w[1] + " " + describe(f);
}

std::string dispatch(ControlTarget& t, const std::vector<std::string>& w) {
  if (w.empty()) throw Refusal{"empty request; try help"};
  const std::string& verb = w[0];
  if (verb == "ping" && w.size() == 1) return std::string("ok helmcal simulated lab ") + version();
  if (verb == "help" && w.size() == 1) return std::string("ok ") + kHelp;
  if (verb == "orient") {
    if (w.size() != 2) throw Refusal{"orient needs one of initial, z180, y180, x180"};
    const auto o = hardware::parse_orientation(w[1]);
    if (!o) throw Refusal{"unknown orientation '" + w[1] + "'; use initial, z180, y180 or x180"};
    t.set_orientation(*o);
    return "ok orientation " + std::string(hardware::to_string(*o));
  }
  if (verb == "reference_at") {
    if (w.size() != 2) throw Refusal{"reference_at needs one place, x,y,z in metres from the coil centre"};
    t.set_reference_position(place_m(w[1]));
    return "ok reference_at_m=" + vec(t.reference_position_m());
  }
  if (verb == "reference_at?" && w.size() == 1) return "ok reference_at_m=" + vec(t.reference_position_m());
  if (verb == "orientation?" && w.size() == 1) return "ok " + std::string(hardware::to_string(t.orientation()));
  if (verb == "supply?" && w.size() == 1) {
    const auto s = t.supply_state();
    return std::string("ok outputs=") + (s.outputs_on ? "on" : "off") + " setpoint_a=" + vec(s.setpoint_a) +
           " output_a=" + vec(s.output_a) + " status_bits=" + std::to_string(s.status_bits);
  }
  if (verb == "relays?" && w.size() == 1) {
    const auto r = t.relay_state();
    if (!r.present) return std::string("ok relays=none");
    std::string bits;
    for (bool b : r.reversed) bits += b ? '1' : '0';
    return "ok relays=on reversed=" + bits + " switches=" + std::to_string(r.switches) +
           " under_current=" + std::to_string(r.under_current);
  }
  if (verb == "field?" && w.size() == 1) {
    return "ok centre_ut=" + vec(t.field_at_centre_ut()) + " sensor_ut=" + vec(t.field_in_sensor_frame_ut());
  }
  if (verb == "field?" && w.size() == 2) {
    const auto names = t.sensor_names();
    if (std::find(names.begin(), names.end(), w[1]) == names.end()) {
      throw Refusal{"no sensor named '" + w[1] + "'; field? alone gives the centre field"};
    }
    return "ok sensor:" + w[1] + " fixture_ut=" + vec(t.field_at_sensor_ut(w[1]));
  }
  if (verb == "ambient?" && w.size() == 1) {
    std::ostringstream elapsed;
    elapsed.precision(9);
    elapsed << t.elapsed_s();
    return "ok t_s=" + elapsed.str() + " ambient_ut=" + vec(t.ambient_change_ut());
  }
  if (verb == "links?" && w.size() == 1) {
    std::string out;
    for (const auto& link : t.supply_links()) out += (out.empty() ? "" : " | ") + describe_link(link, t.link_faults(link));
    return "ok " + (out.empty() ? std::string("links=one") : out);
  }
  if (verb == "faults?" && w.size() == 1) {
    std::string out = "ok modbus " + describe(t.modbus_faults()) + " | sensor " +
                      describe(t.serial_faults(SerialDevice::sensor)) + " | reference " +
                      describe(t.serial_faults(SerialDevice::reference));
    // Several sensors: each by name too (the one-sensor reply stays as it was).
    const auto names = t.sensor_names();
    if (names.size() > 1) {
      for (const auto& name : names) out += " | sensor:" + name + " " + describe(t.named_sensor_faults(name));
    }
    return out;
  }
  if (verb == "fault" && w.size() >= 2) {
    if (w[1] == "modbus") return fault_modbus(t, w);
    if (w[1] == "link") return fault_link(t, w);
    if (w[1] == "sensor") return fault_serial(t, SerialDevice::sensor, w);
    if (w[1] == "reference") return fault_serial(t, SerialDevice::reference, w);
    if (w[1].rfind("sensor:", 0) == 0) {
      const std::string name = w[1].substr(7);
      const auto names = t.sensor_names();
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        std::string known;
        for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
        throw Refusal{"no sensor named '" + name + "'" + (known.empty() ? std::string("; use fault sensor") : "; sensors: " + known)};
      }
      return fault_serial(t, SerialDevice::sensor, w, name);
    }
    if (w[1] == "supply") {
      const auto [key, value] = w.size() == 3 ? key_value(w[2]) : std::pair<std::string, std::string>{};
      if (key != "trip") throw Refusal{"fault supply needs trip=BIT (0 over-current, 1 over-temperature, 2 interlock, 3 watchdog)"};
      const int bit = integer("trip", value, 0, 15);
      t.trip_supply(bit);
      return "ok supply tripped bit " + std::to_string(bit);
    }
    if (w[1] == "clear" && w.size() == 2) {
      for (const auto& link : t.supply_links()) t.set_link_faults(link, {});  // model 0: as configured
      t.set_modbus_faults({});
      t.set_serial_faults(SerialDevice::sensor, {});
      for (const auto& name : t.sensor_names()) t.set_named_sensor_faults(name, {});
      t.set_serial_faults(SerialDevice::reference, {});
      return "ok faults cleared";
    }
  }
  throw Refusal{"unknown request '" + verb + (w.size() > 1 ? " " + w[1] : std::string()) + "'; try help"};
}

}  // namespace

std::string describe(const SimModbusFaults& f) {
  return "drop=" + reply_number(f.drop_probability) + " late=" + reply_number(f.late_probability) +
         " late_ms=" + std::to_string(f.late_ms) + " exception=" + reply_number(f.exception_probability);
}

std::string describe(const SerialFaultState& f) {
  return "garbage=" + reply_number(f.garbage_probability) + " partial=" + reply_number(f.partial_probability) +
         " stall=" + (f.stalled ? "on" : "off") + " unplugged=" + (f.unplugged ? "yes" : "no") +
         " overflow=" + (f.overflow ? "on" : "off");
}

std::string handle_control_line(ControlTarget& target, std::string_view line) {
  try {
    return dispatch(target, split(line));
  } catch (const Refusal& r) {
    return "error " + r.reason;
  } catch (const std::exception& e) {
    return std::string("error ") + e.what();
  }
}

}  // namespace helmcal::sim
