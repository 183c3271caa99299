#include "hardware/sim/simulated_lab.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <arpa/inet.h>
#include <unistd.h>

#include "common/error.hpp"
#include "common/yaml_reader.hpp"
#include "hardware/sim/control_protocol.hpp"
#include "hardware/sim/control_server.hpp"
#include "hardware/sim/modbus_rtu_server.hpp"
#include "hardware/sim/per_axis_links.hpp"
#include "hardware/sim/sim_line_sensor.hpp"
#include "hardware/sim/sim_monitor.hpp"
#include "hardware/sim/sim_sensor_slots.hpp"
#include "hardware/sim/sim_reference.hpp"
#include "hardware/sim/sim_sensor.hpp"
#include "hardware/sim/world_config.hpp"

namespace helmcal::sim {

namespace fs = std::filesystem;

namespace {

struct Settings {
  std::string bind = "127.0.0.1";
  int modbus_port = 0;   // 0: a free port
  int control_port = 0;
  bool supply_rtu = false;  // simulation.supply_link: rtu serves the supply on a pseudo-terminal too
  WorldConfig world;
  SimSupplyConfig supply;
  // One per lab sensor, in the lab's order (the first is the primary).
  std::vector<SimSensorSlot> sensors;
  SimReferenceConfig reference;
  std::optional<SimMonitorConfig> monitor;  // when the lab has a monitor: section
  ModbusFaults modbus_faults;
};

// The lab's monitor section must read what the simulated fluxgate writes, or every read would
// time out in the middle of the campaign: refused when the lab starts, at the lab's section.
void check_reads_monitor(const hardware::LabConfig& config) {
  const hardware::ReferenceConfig& r = config.monitor->line;
  const bool reads = r.format == "fields" && r.separator == "," && r.tag == "F" && r.fields == std::array<int, 3>{1, 2, 3} &&
                     (r.field_count == 4 || r.field_count == 0) && r.unit == hardware::FieldUnit::nT && r.checksum;
  if (reads) return;
  throw yaml::error(config.source_path, config.document["monitor"],
                    "monitor cannot read the simulated monitor, a fluxgate streaming 'F,x,y,z*HH' in nT "
                    "(docs/simulation.md): give it tag: F, unit: nT, fields: [1, 2, 3], field_count: 4, checksum: true "
                    "and the default separator and format");
}

Settings parse_settings(const hardware::LabConfig& config) {
  Settings s;
  const std::string& file = config.source_path;
  const YAML::Node& node = config.simulation;
  if (!node || node.IsNull()) {
    throw InputError(file + ": no 'simulation:' section, so there is no simulated lab to start; "
                            "use config/simulated.yaml or add the section (docs/simulation.md)");
  }
  const yaml::Section f(file, node, "simulation",
                        {"bind", "modbus_port", "control_port", "supply_link", "world", "supply", "sensor", "sensors",
                         "reference", "monitor", "ambient", "faults"});
  f.read("bind", s.bind);
  {
    in6_addr scratch{};
    if (::inet_pton(AF_INET, s.bind.c_str(), &scratch) != 1 && ::inet_pton(AF_INET6, s.bind.c_str(), &scratch) != 1) {
      throw f.error_at(f.has("bind") ? f.get("bind") : node,
                       "simulation.bind (or --bind) must be an IP address such as 127.0.0.1 (got '" + s.bind + "')");
    }
  }
  // 0: a free port.
  if (auto v = f.integer("modbus_port", 0, 65535)) s.modbus_port = static_cast<int>(*v);
  if (auto v = f.integer("control_port", 0, 65535)) s.control_port = static_cast<int>(*v);
  if (auto v = f.choice("supply_link", {"tcp", "rtu"})) s.supply_rtu = *v == "rtu";
  s.world = parse_world_config(f.get("world"), file);
  if (!s.world.geometry) s.world.geometry = config.coils.geometry;  // the lab's measured cage is the truth
  s.world.ambient = parse_ambient_disturbance(f.get("ambient"), file);
  s.supply = parse_sim_supply_config(f.get("supply"), file);
  s.sensors = parse_sensor_slots(config, f);
  s.reference = parse_sim_reference_config(f.get("reference"), file);
  if (config.monitor && config.monitor->is_reference) {
    // The simulated reference is the monitor, moved by the simulated operator: no second fluxgate.
    if (f.has("monitor")) {
      throw f.error_at(f.get("monitor"), "simulation.monitor describes a separate monitor, and the lab's monitor: "
                                         "is use: reference (the simulated reference, moved to its place): remove "
                                         "simulation.monitor, or give monitor: its own port");
    }
  } else if (config.monitor) {
    s.monitor = parse_sim_monitor_config(f.get("monitor"), file);
    // The lab says where its monitor stands; the simulation may put the true one elsewhere.
    if (!s.monitor->position_m) s.monitor->position_m = config.monitor->position_m;
    check_reads_monitor(config);
  } else if (f.has("monitor")) {
    throw f.error_at(f.get("monitor"), "simulation.monitor describes a monitor the lab does not have: add a monitor: "
                                       "section (docs/lab-config.md) or remove simulation.monitor");
  }
  const yaml::Section faults = f.child("faults", {"modbus"});
  s.modbus_faults = parse_modbus_faults(faults.get("modbus"), file);
  // The drivers trust supply.limits.max_current_a; a simulated device that allows less would
  // refuse a setpoint in the middle of a run, which is the config's mistake, not the lab's.
  const double configured_a = config.supply.limits.max_current_a;
  if (s.supply.topology == SimSupplyConfig::Topology::per_axis) {
    const RidenModel model = riden_model(s.supply.model_id);
    if (configured_a > model.max_current_a) {
      throw f.error_at(f.get("supply"), fmt::format("supply.limits.max_current_a is {} A but the simulated {} units are "
                                                    "rated {} A: lower the first or set another model_id",
                                                    configured_a, model.name, model.max_current_a));
    }
    (void)per_axis_links(config.supply, file);  // refuses a map that three units and a board cannot serve
  } else if (configured_a > s.supply.max_current_a) {
    const yaml::Section supply = f.child("supply");
    throw supply.error_at(supply.has("max_current_a") ? supply.get("max_current_a") : node,
                          fmt::format("supply.limits.max_current_a is {} A but the simulated supply allows only {} A "
                                      "(simulation.supply.max_current_a): lower the first or raise the second",
                                      configured_a, s.supply.max_current_a));
  }
  return s;
}

// Clients cannot connect to the wildcard address; they reach a server bound to it on loopback.
std::string connect_host(const std::string& bind) {
  if (bind == "0.0.0.0") return "127.0.0.1";
  if (bind == "::") return "::1";
  return bind;
}

std::string make_temp_dir() {
  const char* base = std::getenv("TMPDIR");
  std::string templ = std::string(base && *base ? base : "/tmp") + "/helmcal-sim-XXXXXX";
  if (!::mkdtemp(templ.data())) {
    throw JobError("simulated lab: cannot create a folder for the device links in " + templ +
                   "; check that TMPDIR is writable");
  }
  return templ;
}

void write_atomically(const std::string& path, const std::string& text, const char* what) {
  // Another process may be polling for this file: it must never see half of it.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw JobError(std::string("cannot write the ") + what + " to " + tmp + "; check the folder exists and is writable");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw JobError(std::string("cannot write the ") + what + " to " + path + " (" + ec.message() + ")");
  }
}

SerialFaultState to_state(const SerialFaults& f) {
  return {f.garbage_probability, f.partial_probability, f.stalled, f.unplugged, f.overflow};
}
SerialFaults to_faults(const SerialFaultState& f) {
  SerialFaults out;
  out.garbage_probability = f.garbage_probability;
  out.partial_probability = f.partial_probability;
  out.stalled = f.stalled;
  out.unplugged = f.unplugged;
  out.overflow = f.overflow;
  return out;
}

}  // namespace

namespace {

// Where one link of the lab config reaches the simulated lab: kind, host and port or device and baud.
struct SimLinkTarget {
  bool rtu = false;
  std::string host;
  int port = 0;
  std::string device;
  int baud = 0;
};

void point_link(hardware::ModbusLinkConfig& link, const SimLinkTarget& t) {
  if (t.rtu) {
    link.kind = hardware::ModbusLinkConfig::Kind::rtu;
    link.rtu.device = t.device;
    link.rtu.baud = t.baud;
  } else {
    link.kind = hardware::ModbusLinkConfig::Kind::tcp;
    link.tcp.host = t.host;
    link.tcp.port = t.port;
  }
}

YAML::Node point_link_node(YAML::Node link, const SimLinkTarget& t) {
  if (t.rtu) {
    for (const char* tcp_key : {"host", "port"}) link.remove(tcp_key);
    link["type"] = "rtu";
    link["device"] = t.device;
    link["baud"] = t.baud;
  } else {
    for (const char* rtu_key : {"device", "baud", "parity", "data_bits", "stop_bits"}) link.remove(rtu_key);
    link["type"] = "tcp";
    link["host"] = t.host;
    link["port"] = t.port;
  }
  return link;
}

}  // namespace

struct SimulatedLab::Impl : ControlTarget {
  hardware::LabConfig config;
  Settings settings;
  std::string link_dir;
  std::unique_ptr<World> world;
  // topology: single
  std::unique_ptr<SimSupply> supply;
  std::unique_ptr<ModbusServer> modbus;
  std::unique_ptr<ModbusRtuServer> modbus_rtu;  // with simulation.supply_link: rtu
  // topology: per_axis
  std::unique_ptr<PerAxisSupply> per_axis;
  std::map<std::string, int> per_axis_links;  // lab config link name -> PerAxisSupply link
  // One device per lab sensor, in the lab's order: either a bridge or a line sensor.
  struct SensorDevice {
    std::string name;
    std::unique_ptr<SimSensorDevice> bridge;
    std::unique_ptr<SimLineSensorDevice> line;
    void start() { bridge ? bridge->start() : line->start(); }
    void stop() { bridge ? bridge->stop() : line->stop(); }
    std::string path() const { return bridge ? bridge->path() : line->path(); }
    void set_faults(const SerialFaults& f) { bridge ? bridge->set_faults(f) : line->set_faults(f); }
    SerialFaults faults() const { return bridge ? bridge->faults() : line->faults(); }
  };
  std::vector<SensorDevice> sensors;
  std::unique_ptr<SimReferenceDevice> reference;
  std::unique_ptr<SimMonitorDevice> monitor;  // when the lab has a monitor: section

  SensorDevice& sensor_named(const std::string& name) {
    for (SensorDevice& d : sensors) {
      if (d.name == name) return d;
    }
    throw JobError("simulated lab: no sensor named '" + name + "'; its sensors: " + sensor_names_text(config));
  }
  const SensorDevice& sensor_named(const std::string& name) const { return const_cast<Impl*>(this)->sensor_named(name); }
  std::unique_ptr<ControlServer> control;
  mutable std::mutex faults_mutex;
  ModbusFaults current_modbus_faults;
  bool running = false;

  std::map<std::string, SimLinkTarget> link_targets() const;

  void apply_modbus_faults(const ModbusFaults& f) {
    current_modbus_faults = f;
    if (per_axis) {
      for (int k = 0; k < PerAxisSupply::kLinkCount; ++k) per_axis->set_faults(k, f);
      return;
    }
    modbus->set_faults(f);
    if (modbus_rtu) modbus_rtu->set_faults(f);
  }

  // --- ControlTarget: what the simulation control may do ---
  void set_orientation(hardware::Orientation o) override { world->set_orientation(o); }
  hardware::Orientation orientation() const override { return world->orientation(); }
  void set_reference_position(const Vec3& p) override { world->set_reference_position(p); }
  Vec3 reference_position_m() const override { return world->reference_position_m(); }
  sim::SimSupplyState supply_state() const override {
    if (per_axis) return per_axis->state();
    return {supply->outputs_on(), supply->setpoint_a(), supply->output_a(), supply->status_bits()};
  }
  sim::SimRelayState relay_state() const override {
    if (per_axis) {
      const RelayCounts c = per_axis->relay_counts();
      return {true, c.reversed, c.switches, c.under_current};
    }
    if (!supply->has_relays()) return {};
    const RelayCounts c = supply->relay_counts();
    return {true, c.reversed, c.switches, c.under_current};
  }
  Vec3 field_at_centre_ut() const override { return world->field_at_centre_ut(); }
  Vec3 field_in_sensor_frame_ut() const override { return world->field_in_sensor_frame_ut(); }
  double elapsed_s() const override { return world->elapsed_s(); }
  Vec3 ambient_change_ut() const override { return world->ambient_change_ut(); }
  void set_modbus_faults(const sim::SimModbusFaults& f) override {
    std::lock_guard lock(faults_mutex);
    ModbusFaults next = current_modbus_faults;
    next.drop_probability = f.drop_probability;
    next.late_probability = f.late_probability;
    next.late_ms = f.late_ms;
    next.exception_probability = f.exception_probability;
    apply_modbus_faults(next);
  }
  sim::SimModbusFaults modbus_faults_view() const {
    std::lock_guard lock(faults_mutex);
    return {current_modbus_faults.drop_probability, current_modbus_faults.late_probability,
            current_modbus_faults.late_ms, current_modbus_faults.exception_probability};
  }
  sim::SimModbusFaults modbus_faults() const override { return modbus_faults_view(); }
  void close_modbus_connections() override {
    if (per_axis) {
      for (int k = 0; k < PerAxisSupply::kLinkCount; ++k) per_axis->close_connections(k);
      return;
    }
    modbus->close_connections();
  }
  void trip_supply(int bit) override {
    if (per_axis) {
      for (int axis = 0; axis < 3; ++axis) per_axis->unit(axis).trip();  // a Riden knows only its OCP
      return;
    }
    supply->trip(bit);
  }
  std::vector<std::string> supply_links() const override {
    if (!per_axis) return {};
    return {PerAxisSupply::kLinkNames, PerAxisSupply::kLinkNames + PerAxisSupply::kLinkCount};
  }
  LinkFaultState link_faults(const std::string& name) const override {
    const int k = PerAxisSupply::link_index(name);
    LinkFaultState s;
    if (!per_axis || k < 0) return s;
    const ModbusFaults f = per_axis->faults(k);
    s.modbus = {f.drop_probability, f.late_probability, f.late_ms, f.exception_probability};
    s.unplugged = per_axis->unplugged(k);
    if (k != PerAxisSupply::kRelayLink) s.model_id = per_axis->unit(k).model_id();
    return s;
  }
  void set_link_faults(const std::string& name, const LinkFaultState& s) override {
    const int k = PerAxisSupply::link_index(name);
    if (!per_axis || k < 0) return;
    ModbusFaults f = per_axis->faults(k);
    f.drop_probability = s.modbus.drop_probability;
    f.late_probability = s.modbus.late_probability;
    f.late_ms = s.modbus.late_ms;
    f.exception_probability = s.modbus.exception_probability;
    per_axis->set_faults(k, f);
    per_axis->set_unplugged(k, s.unplugged);
    if (k != PerAxisSupply::kRelayLink) per_axis->unit(k).set_model_id(s.model_id > 0 ? s.model_id : settings.supply.model_id);
  }
  void set_serial_faults(SerialDevice d, const SerialFaultState& f) override {
    if (d == SerialDevice::sensor) sensors.front().set_faults(to_faults(f));
    else reference->set_faults(to_faults(f));
  }
  SerialFaultState serial_faults(SerialDevice d) const override {
    return to_state(d == SerialDevice::sensor ? sensors.front().faults() : reference->faults());
  }
  std::vector<std::string> sensor_names() const override {
    std::vector<std::string> out;
    for (const SensorDevice& d : sensors) out.push_back(d.name);
    return out;
  }
  void set_named_sensor_faults(const std::string& name, const SerialFaultState& f) override {
    sensor_named(name).set_faults(to_faults(f));
  }
  SerialFaultState named_sensor_faults(const std::string& name) const override {
    return to_state(sensor_named(name).faults());
  }
  Vec3 field_at_sensor_ut(const std::string& name) const override {
    const SensorDevice& d = sensor_named(name);
    return world->field_in_sensor_frame_at_ut(d.bridge ? d.bridge->config().position_m : d.line->config().position_m);
  }
};

void check_simulated_lab(const hardware::LabConfig& config) { (void)parse_settings(config); }

SimulatedLab::SimulatedLab(const hardware::LabConfig& config) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.config = config;
  m.settings = parse_settings(config);
  m.link_dir = make_temp_dir();
  // Stable names for the pseudo-terminals: after an unplug the kernel hands out a new /dev/pts/N,
  // and a driver reopening its configured path must still find the device.
  for (SimSensorSlot& slot : m.settings.sensors) {
    // The reference's link keeps its name; a sensor that is called so gets another.
    const std::string link = m.link_dir + "/" + (slot.name == "reference" ? "reference_sensor" : slot.name);
    if (slot.bridge.link_path.empty()) slot.bridge.link_path = link;
    if (slot.line.link_path.empty()) slot.line.link_path = link;
  }
  if (m.settings.reference.link_path.empty()) m.settings.reference.link_path = m.link_dir + "/reference";
  if (m.settings.monitor && m.settings.monitor->link_path.empty()) m.settings.monitor->link_path = m.link_dir + "/monitor";
  m.world = std::make_unique<World>(m.settings.world);
  const SimSupplyConfig& sc = m.settings.supply;
  if (sc.topology == SimSupplyConfig::Topology::per_axis) {
    PerAxisSupplyConfig pc;
    pc.rtu = m.settings.supply_rtu;
    pc.bind = m.settings.bind;
    pc.unit.unit_id = sc.unit_id;
    pc.unit.model_id = sc.model_id;
    pc.unit.v_set_v = sc.v_set_v;
    pc.unit.coil_resistance_ohm = sc.coil_resistance_ohm;
    pc.unit.readback_noise_a = sc.readback_noise_a;
    pc.unit.input_voltage_v = sc.input_voltage_v;
    pc.unit.seed = sc.seed;
    pc.relay_threshold_a = sc.relay_threshold_a;
    pc.faults = m.settings.modbus_faults;
    m.per_axis = std::make_unique<PerAxisSupply>(*m.world, pc);
    m.per_axis_links = per_axis_links(config.supply, config.source_path);
  } else {
    m.supply = std::make_unique<SimSupply>(*m.world, sc);
    m.modbus = std::make_unique<ModbusServer>(*m.supply, m.settings.bind, m.settings.modbus_port);
    if (m.settings.supply_rtu) m.modbus_rtu = std::make_unique<ModbusRtuServer>(*m.supply);
  }
  {
    std::lock_guard lock(m.faults_mutex);
    m.apply_modbus_faults(m.settings.modbus_faults);
  }
  for (const SimSensorSlot& slot : m.settings.sensors) {
    Impl::SensorDevice d;
    d.name = slot.name;
    if (slot.kind == hardware::SensorKind::line) d.line = std::make_unique<SimLineSensorDevice>(*m.world, slot.line);
    else d.bridge = std::make_unique<SimSensorDevice>(*m.world, slot.bridge);
    m.sensors.push_back(std::move(d));
  }
  m.reference = std::make_unique<SimReferenceDevice>(*m.world, m.settings.reference);
  if (m.settings.monitor) m.monitor = std::make_unique<SimMonitorDevice>(*m.world, *m.settings.monitor);
  Impl* target = impl_.get();
  m.control = std::make_unique<ControlServer>(
      [target](std::string_view line) { return handle_control_line(*target, line); }, m.settings.bind,
      m.settings.control_port);
}

SimulatedLab::~SimulatedLab() {
  stop();
  std::error_code ec;
  if (impl_ && !impl_->link_dir.empty()) fs::remove_all(impl_->link_dir, ec);
}

void SimulatedLab::start() {
  auto& m = *impl_;
  if (m.running) return;
  try {
    if (m.per_axis) m.per_axis->start();
    if (m.modbus) m.modbus->start();
    if (m.modbus_rtu) m.modbus_rtu->start();
    for (auto& d : m.sensors) d.start();
    m.reference->start();
    if (m.monitor) m.monitor->start();
    m.control->start();
  } catch (...) {
    stop();
    throw;
  }
  m.running = true;
}

void SimulatedLab::stop() {
  if (!impl_) return;
  auto& m = *impl_;
  // Control first (nobody may turn things back on), then the supply to zero, then the devices.
  if (m.control) m.control->stop();
  if (m.supply) {
    m.supply->set_setpoint_a(Vec3::Zero());
    m.supply->set_outputs(false);
  }
  if (m.per_axis) m.per_axis->stop();
  if (m.modbus) m.modbus->stop();
  if (m.modbus_rtu) m.modbus_rtu->stop();
  for (auto& d : m.sensors) d.stop();
  if (m.reference) m.reference->stop();
  if (m.monitor) m.monitor->stop();
  m.running = false;
}

bool SimulatedLab::running() const { return impl_->running; }

Endpoints SimulatedLab::endpoints() const {
  const auto& m = *impl_;
  Endpoints e;
  if (m.per_axis) {
    for (int k = 0; k < PerAxisSupply::kLinkCount; ++k) e.modbus_links[PerAxisSupply::kLinkNames[k]] = m.per_axis->endpoint(k);
  } else {
    e.modbus = connect_host(m.settings.bind) + ":" + std::to_string(m.modbus->port());
    if (m.modbus_rtu) e.modbus_rtu = m.modbus_rtu->client_path();
  }
  e.sensor = m.sensors.front().path();
  for (const auto& d : m.sensors) e.sensors[d.name] = d.path();
  e.reference = m.reference->path();
  if (m.monitor) e.monitor = m.monitor->path();
  e.control = "tcp://" + connect_host(m.settings.bind) + ":" + std::to_string(m.control->port());
  return e;
}

// The simulator end of each link of the config: with topology single every link reaches the one
// supply (named links become separate connections to it); with per_axis each reaches its unit or
// the relay board. Links the map uses nowhere are left as they are.
std::map<std::string, SimLinkTarget> SimulatedLab::Impl::link_targets() const {
  const Impl& m = *this;
  std::map<std::string, SimLinkTarget> out;
  auto target_for = [&](int per_axis_link) {
    SimLinkTarget t;
    if (m.per_axis) {
      t.rtu = m.per_axis->rtu();
      if (t.rtu) {
        t.device = m.per_axis->endpoint(per_axis_link);
        t.baud = m.per_axis->baud();
      } else {
        t.host = m.per_axis->host();
        t.port = m.per_axis->port(per_axis_link);
      }
    } else if (m.modbus_rtu) {
      t.rtu = true;
      t.device = m.modbus_rtu->client_path();
      t.baud = m.modbus_rtu->baud();
    } else {
      t.host = connect_host(m.settings.bind);
      t.port = m.modbus->port();
    }
    return t;
  };
  if (m.per_axis) {
    for (const auto& [name, index] : m.per_axis_links) out[name] = target_for(index);
    return out;
  }
  out[hardware::kDefaultLink] = target_for(0);
  for (const auto& [name, link] : m.config.supply.links) out[name] = target_for(0);
  return out;
}

hardware::LabConfig SimulatedLab::lab_config() const {
  const auto& m = *impl_;
  hardware::LabConfig c = m.config;
  const Endpoints e = endpoints();
  for (const auto& [name, target] : m.link_targets()) point_link(hardware::link_config(c.supply, name), target);
  for (hardware::LabSensor& s : c.sensors) {
    hardware::SerialSettings& serial = s.kind == hardware::SensorKind::line ? s.line.serial : s.bridge.serial;
    serial.path = e.sensors.at(s.name);
    serial.backend = "auto";
  }
  c.reference.serial.path = e.reference;
  c.reference.serial.backend = "auto";
  if (c.monitor && !c.monitor->is_reference) {
    c.monitor->line.serial.path = e.monitor;
    c.monitor->line.serial.backend = "auto";
  }
  c.simulation_control = e.control;
  return c;
}

void SimulatedLab::write_lab_config(const std::string& path) const {
  const auto& m = *impl_;
  const Endpoints e = endpoints();
  if (!m.config.document || !m.config.document.IsMap()) {
    throw JobError("simulated lab: the lab config was not read from a YAML document, so it cannot be written back");
  }
  YAML::Node doc = YAML::Clone(m.config.document);
  doc.remove("simulation");
  doc["simulation_control"] = e.control;
  const std::string name = m.config.name.empty() ? "simulated lab" : m.config.name;
  doc["name"] = name + " (running, written by helmcal simulate)";

  YAML::Node supply = doc["supply"];
  // Every link the map uses, written in full: a link a preset defines (a real lab's serial port)
  // is overridden here, key by key, as an inline section overrides a preset.
  for (const auto& [name, target] : m.link_targets()) {
    if (name == hardware::kDefaultLink) {
      supply["link"] = point_link_node(supply["link"] && supply["link"].IsMap() ? supply["link"]
                                                                                : YAML::Node(YAML::NodeType::Map), target);
      continue;
    }
    if (!supply["links"] || !supply["links"].IsMap()) supply["links"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node link = supply["links"][name];
    supply["links"][name] = point_link_node(link && link.IsMap() ? link : YAML::Node(YAML::NodeType::Map), target);
  }
  // A preset path is relative to the file it is written in: write the one that was found (beside
  // that file or in the share folder), absolute, for the new file.
  if (const auto preset = supply["register_map"]; preset && preset.IsScalar()) {
    if (!m.config.supply.register_map_path.empty()) supply["register_map"] = m.config.supply.register_map_path;
  }
  auto point_serial = [](YAML::Node section, const std::string& device_path) {
    if (section["serial"] && section["serial"].IsMap()) {
      section["serial"]["path"] = device_path;
      section["serial"].remove("backend");
    } else {
      section["serial"] = device_path;
    }
  };
  if (doc["sensors"] && doc["sensors"].IsMap()) {
    for (const auto& entry : e.sensors) point_serial(doc["sensors"][entry.first], entry.second);
  } else {
    point_serial(doc["sensor"], e.sensor);
  }
  point_serial(doc["reference"], e.reference);
  if (!e.monitor.empty()) point_serial(doc["monitor"], e.monitor);
  YAML::Emitter out;
  out << doc;
  const std::string header = "# Written by `helmcal simulate` for the simulated lab now running; valid while it runs.\n"
                             "# Use it as --config from another process (docs/simulation.md).\n";
  write_atomically(path, header + out.c_str() + "\n", "lab config");
}

void SimulatedLab::write_endpoints_json(const std::string& path) const {
  const Endpoints e = endpoints();
  nlohmann::json j = {{"sensor", e.sensor}, {"reference", e.reference}, {"control", e.control}};
  const auto& sensors = impl_->config.sensors;
  if (sensors.size() > 1 || sensors.front().name != hardware::kSingleSensorName) j["sensors"] = e.sensors;
  if (!e.monitor.empty()) j["monitor"] = e.monitor;
  if (!e.modbus.empty()) j["modbus"] = e.modbus;
  if (!e.modbus_rtu.empty()) j["modbus_rtu"] = e.modbus_rtu;
  if (!e.modbus_links.empty()) j["modbus_links"] = e.modbus_links;
  write_atomically(path, j.dump(2) + "\n", "endpoints file");
}

World& SimulatedLab::world() { return *impl_->world; }
SimSupply& SimulatedLab::supply() {
  if (!impl_->supply) {
    throw JobError("simulated lab: topology per_axis has no single three-channel supply; use per_axis_supply()");
  }
  return *impl_->supply;
}
bool SimulatedLab::per_axis() const { return impl_->per_axis != nullptr; }
PerAxisSupply& SimulatedLab::per_axis_supply() {
  if (!impl_->per_axis) throw JobError("simulated lab: per_axis_supply() needs simulation.supply.topology: per_axis");
  return *impl_->per_axis;
}
SimSupplyState SimulatedLab::supply_state() const { return impl_->supply_state(); }
SimRelayState SimulatedLab::relay_state() const { return impl_->relay_state(); }

void SimulatedLab::set_modbus_faults(const ModbusFaults& faults) {
  std::lock_guard lock(impl_->faults_mutex);
  impl_->apply_modbus_faults(faults);
}
ModbusFaults SimulatedLab::modbus_faults() const {
  std::lock_guard lock(impl_->faults_mutex);
  return impl_->current_modbus_faults;
}
void SimulatedLab::close_modbus_connections() { impl_->close_modbus_connections(); }
ModbusServer::Stats SimulatedLab::modbus_stats() const {
  const auto& m = *impl_;
  if (!m.per_axis) return m.modbus_rtu ? m.modbus_rtu->stats() : m.modbus->stats();
  ModbusServer::Stats sum;
  for (int k = 0; k < PerAxisSupply::kLinkCount; ++k) {
    const auto s = m.per_axis->stats(k);
    sum.requests += s.requests;
    sum.dropped += s.dropped;
    sum.late += s.late;
    sum.exceptions += s.exceptions;
    sum.connections += s.connections;
  }
  return sum;
}
void SimulatedLab::set_sensor_faults(const SerialFaults& faults) { impl_->sensors.front().set_faults(faults); }
void SimulatedLab::set_sensor_faults(const std::string& name, const SerialFaults& faults) {
  impl_->sensor_named(name).set_faults(faults);
}
SerialFaults SimulatedLab::sensor_faults(const std::string& name) const { return impl_->sensor_named(name).faults(); }
std::vector<std::string> SimulatedLab::sensor_names() const { return impl_->sensor_names(); }
void SimulatedLab::set_reference_faults(const SerialFaults& faults) { impl_->reference->set_faults(faults); }
bool SimulatedLab::has_monitor() const { return impl_->monitor != nullptr; }
const SimMonitorConfig& SimulatedLab::monitor_config() const {
  if (!impl_->monitor) throw JobError("simulated lab: it has no monitor; the lab config needs a monitor: section");
  return impl_->monitor->config();
}
SerialFaults SimulatedLab::sensor_faults() const { return impl_->sensors.front().faults(); }
SerialFaults SimulatedLab::reference_faults() const { return impl_->reference->faults(); }

}  // namespace helmcal::sim
