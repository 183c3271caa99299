// Bring-up commands: `helmcal ports`, `check`, `field`, `read` (docs/lab-config.md). They talk
// to one instrument at a time, so an operator can find what is wrong before a campaign.
#include <Eigen/LU>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iomanip>
#include <algorithm>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/stop_signal.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/serial/port_list.hpp"
#include "session/lab_session.hpp"

namespace helmcal::app {

namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;
using hardware::Vec3;

std::optional<std::string> optional_path(const std::string& s) {
  return s.empty() ? std::nullopt : std::optional<std::string>(s);
}

std::string fixed(double v, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << v;
  return out.str();
}

std::string vec(const Vec3& v, int decimals) {
  return fixed(v(0), decimals) + " " + fixed(v(1), decimals) + " " + fixed(v(2), decimals);
}

void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], r[i].size());
    }
  }
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) {
      line += r[i];
      if (i + 1 < r.size()) line += std::string(width[i] - r[i].size() + 2, ' ');
    }
    std::cout << line << "\n";
  }
  std::cout.flush();
}

// --- ports ---

int run_ports() {
  const auto ports = hardware::list_serial_ports();
  if (ports.empty()) {
    std::cout << "no serial ports found (pseudo-terminals are not listed; plug in the USB adapters and retry)\n";
    return kExitDone;
  }
  std::vector<std::vector<std::string>> rows{{"PORT", "DESCRIPTION", "USB VID:PID", "SERIAL NUMBER"}};
  for (const auto& p : ports) {
    rows.push_back({p.path, p.description, p.usb_vid_pid.empty() ? "-" : p.usb_vid_pid,
                    p.serial_number.empty() ? "-" : p.serial_number});
  }
  print_table(rows);
  // The names a config should use: /dev/ttyUSBn follows the order of plugging, by-path follows
  // the USB socket, by-id the adapter (and is the same for every adapter without a serial number).
  for (const auto& p : ports) {
    if (p.by_path.empty() && p.by_id.empty()) continue;
    std::cout << "\n" << p.path << "\n";
    for (const auto& n : p.by_path) std::cout << "  by-path  " << n << "\n";
    for (const auto& n : p.by_id) std::cout << "  by-id    " << n << "\n";
  }
  if (std::any_of(ports.begin(), ports.end(), [](const hardware::PortInfo& p) {
        return p.serial_number.empty() && p.usb_vid_pid.size() == 9;
      })) {
    std::cout << "\nA USB adapter without a serial number (a CH340: the Riden, a Nano clone) has by-id names that "
                 "cannot tell two of its kind apart: give such ports by their by-path name, which follows the USB "
                 "socket (docs/bring-up.md).\n";
  }
  std::cout.flush();
  return kExitDone;
}

// --- check ---

struct CheckOptions {
  std::string config;
  int samples = 10;
  int timeout_ms = 2000;
};

// Reads n samples after the first and reports their rate and mean magnitude.
std::string stream_detail(hardware::Magnetometer& m, int n, std::chrono::milliseconds timeout) {
  m.flush();
  m.read(timeout);
  const auto start = SteadyClock::now();
  Vec3 sum = Vec3::Zero();
  int overflow = 0;
  for (int i = 0; i < n; ++i) {
    const auto s = m.read(timeout);
    sum += s.field_ut;
    overflow += s.overflow ? 1 : 0;
  }
  const double seconds = std::chrono::duration<double>(SteadyClock::now() - start).count();
  const double rate = seconds > 0 ? n / seconds : 0.0;
  const Vec3 mean = sum / n;
  std::string d = std::to_string(n) + " samples at " + fixed(rate, 1) + " Hz (nominal " + fixed(m.rate_hz(), 1) +
                  "), mean " + vec(mean, 2) + " uT, |B| " + fixed(mean.norm(), 2) + " uT";
  if (overflow) d += ", " + std::to_string(overflow) + " overflowed";
  return d;
}

int run_check(const CheckOptions& o) {
  session::InstrumentSession lab(optional_path(o.config), {"check", ""});
  std::cout << "checking " << lab.config().name << " from " << lab.describe() << "\n";
  const std::chrono::milliseconds timeout(o.timeout_ms);
  std::vector<std::vector<std::string>> rows{{"INSTRUMENT", "RESULT", "DETAIL"}};
  bool all_ok = true;
  auto check = [&](const std::string& name, const std::function<std::string()>& probe) {
    try {
      rows.push_back({name, "ok", probe()});
    } catch (const std::exception& e) {
      all_ok = false;
      rows.push_back({name, "FAILED", e.what()});
    }
  };
  check("supply", [&] {
    lab.supply().configure();
    const auto s = lab.supply().status();
    std::string d = lab.supply().describe() + "; outputs " + (s.outputs_on ? "on" : "off") + "; readback " +
                    vec(s.readback_a, 4) + " A; limit " + fixed(lab.supply().limits().max_current_a, 2) + " A";
    d += s.faults.empty() ? "; no faults" : "; FAULTS:";
    for (const auto& f : s.faults) d += " " + f;
    if (!s.faults.empty()) throw hardware::HardwareError(d + " (clear the fault on the supply, then retry)");
    return d;
  });
  for (const std::string& name : lab.sensor_names()) {
    check(name == hardware::kSingleSensorName ? "sensor" : "sensor " + name, [&] {
      hardware::Magnetometer& sensor = lab.sensor(name);
      const std::string id = sensor.open();
      const std::string d = sensor.describe() + ": " + id + "; " + stream_detail(sensor, o.samples, timeout);
      sensor.close();
      return d;
    });
  }
  check("reference", [&] {
    const std::string id = lab.reference().open();
    const std::string d =
        lab.reference().describe() + ": " + id + "; " + stream_detail(lab.reference(), o.samples, timeout);
    lab.reference().close();
    return d;
  });
  if (lab.fixture()) {
    check("fixture", [&] {
      return "simulated operator at " + *lab.config().simulation_control + ", satellite " +
             std::string(hardware::describe(lab.fixture()->orientation()));
    });
  } else {
    rows.push_back({"fixture", "-", "turned by hand (no simulation control)"});
  }
  print_table(rows);
  std::cout << (all_ok ? "all instruments answer\n" : "some instruments failed: see DETAIL above\n");
  return all_ok ? kExitDone : kExitFailed;
}

// --- field ---

struct FieldOptions {
  std::string config;
  std::vector<double> field_ut;
  std::vector<double> ambient_ut;
  double hold_s = -1.0;
};

int run_field(const FieldOptions& o) {
  // The field is checked against the config before the lab is opened: bad input is exit 2, even
  // while another command holds the lab.
  const std::string config_path = o.config.empty() ? session::default_lab_config_path() : o.config;
  const hardware::LabConfig config = hardware::load_lab_config(config_path);
  const Vec3 target(o.field_ut[0], o.field_ut[1], o.field_ut[2]);
  const Vec3 ambient = o.ambient_ut.size() == 3 ? Vec3(o.ambient_ut[0], o.ambient_ut[1], o.ambient_ut[2]) : Vec3::Zero();
  // I = K^-1 (b - E): the coils make b - E, the ambient field E adds to it.
  const Vec3 current_a = config.coils.matrix_ut_per_a.inverse() * (target - ambient);
  const double limit = config.supply.limits.max_current_a;
  if (current_a.cwiseAbs().maxCoeff() > limit) {
    throw InputError("field " + vec(target, 2) + " uT needs " + vec(current_a, 4) + " A, beyond the supply limit of " +
                     fixed(limit, 2) + " A per channel (supply.limits.max_current_a); ask for a smaller field");
  }
  // The lab, locked for this command, with its guardian when the supply has no watchdog.
  session::CoilSession lab(config_path, {"field", ""});
  hardware::CoilSupply& supply = lab.supply();
  StopSignal stop;
  std::cout << "field " << vec(target, 2) << " uT (coil frame) from " << lab.describe() << ": currents "
            << vec(current_a, 4) << " A via K^-1 of coils.matrix_ut_per_a"
            << (o.ambient_ut.size() == 3 ? " minus the ambient " + vec(ambient, 2) + " uT" : std::string()) << "\n";
  supply.configure();
  int code = kExitDone;
  try {
    supply.activate();
    supply.set_currents(current_a);
    std::cout << "holding; readback " << vec(supply.read_currents(), 4) << " A; "
              << (o.hold_s >= 0 ? "for " + fixed(o.hold_s, 1) + " s" : std::string("press Enter or Ctrl-C to stop"))
              << std::endl;
    const auto limit_ms = o.hold_s >= 0 ? std::optional<std::chrono::milliseconds>(
                                              std::chrono::milliseconds(static_cast<long long>(o.hold_s * 1000)))
                                        : std::nullopt;
    stop.wait(limit_ms, o.hold_s < 0);
  } catch (...) {
    // Whatever failed, the coils must not be left energised.
    try {
      supply.deactivate();
    } catch (const std::exception& e) {
      std::cerr << "helmcal: could not ramp the supply down: " << e.what() << "\n";
    }
    throw;
  }
  supply.deactivate();
  std::cout << "ramped to zero, outputs off" << std::endl;
  return code;
}

// --- read ---

struct ReadOptions {
  std::string config;
  std::string which;
  int count = 10;
  int timeout_ms = 2000;
};

int run_read(const ReadOptions& o) {
  session::InstrumentSession lab(optional_path(o.config), {"read", ""});
  // "monitor": the lab's monitor magnetometer, when it has one (a sensor may not be named so then).
  const bool monitor = o.which == "monitor" && lab.monitor() != nullptr;
  if (o.which == "monitor" && !monitor) {
    const auto names = lab.sensor_names();
    if (std::find(names.begin(), names.end(), "monitor") == names.end()) {
      throw InputError("the lab " + lab.describe() + " has no monitor magnetometer: add its monitor: section "
                       "(docs/lab-config.md), or read the reference or a sensor");
    }
  }
  hardware::Magnetometer& m = o.which == "reference" ? lab.reference() : monitor ? *lab.monitor() : lab.sensor(o.which);
  const std::string id = m.open();
  std::cout << "# " << m.describe() << ": " << id << "\n"
            << "# t_s,raw_0,raw_1,raw_2,bx_ut,by_ut,bz_ut,b_ut,flags\n";
  const auto start = std::chrono::system_clock::now();
  for (int i = 0; i < o.count; ++i) {
    const auto s = m.read(std::chrono::milliseconds(o.timeout_ms));
    const double t = std::chrono::duration<double>(s.time - start).count();
    std::string flags = s.overflow ? "overflow" : "";
    if (s.invalid) flags += flags.empty() ? "invalid" : "|invalid";
    std::cout << fixed(t, 4) << "," << s.raw[0] << "," << s.raw[1] << "," << s.raw[2] << "," << fixed(s.field_ut(0), 3)
              << "," << fixed(s.field_ut(1), 3) << "," << fixed(s.field_ut(2), 3) << "," << fixed(s.field_ut.norm(), 3)
              << "," << flags << "\n";
  }
  const auto st = m.stats();
  std::cout << "# " << st.samples << " samples, " << st.garbage_lines << " garbage lines, " << st.timeouts
            << " timeouts, " << st.reconnects << " reconnects" << std::endl;
  m.close();
  return kExitDone;
}

const char* kConfigHelp = "Lab config (default: the built-in simulated lab, config/simulated.yaml)";

}  // namespace

void add_bringup_commands(CLI::App& app, Runner& runner) {
  auto* ports = app.add_subcommand("ports", "List this machine's serial ports with their USB descriptions and their\n"
                                              "/dev/serial/by-path and by-id names.");
  ports->callback([&runner] { runner.run = [] { return run_ports(); }; });

  auto check_opts = std::make_shared<CheckOptions>();
  auto* check = app.add_subcommand(
      "check", "Check each instrument: connects, identifies itself and reads; a table; exit 1 if any fails.");
  check->add_option("--config", check_opts->config, kConfigHelp);
  check->add_option("--samples", check_opts->samples, "Samples read from each magnetometer (count)")
      ->check(CLI::Range(1, 100000));
  check->add_option("--timeout-ms", check_opts->timeout_ms, "Longest wait for one sample (ms)")
      ->check(CLI::Range(10, 600000));
  check->callback([check_opts, &runner] { runner.run = [check_opts] { return run_check(*check_opts); }; });

  auto field_opts = std::make_shared<FieldOptions>();
  auto* field = app.add_subcommand(
      "field", "Set a field in the coil frame (uT) through K^-1 of the config, hold it, then ramp to zero.");
  field->add_option("--config", field_opts->config, kConfigHelp);
  field->add_option("field", field_opts->field_ut, "BX BY BZ: the field to make, coil frame (uT)")
      ->expected(3)
      ->required();
  field->add_option("--ambient", field_opts->ambient_ut,
                    "AX AY AZ: the ambient (Earth) field to cancel, coil frame (uT); default 0")
      ->expected(3);
  field->add_option("--hold-s", field_opts->hold_s,
                    "Hold for this long (s), then ramp to zero; default: until Enter or Ctrl-C")
      ->check(CLI::Range(0.0, 86400.0));
  field->callback([field_opts, &runner] { runner.run = [field_opts] { return run_field(*field_opts); }; });

  auto read_opts = std::make_shared<ReadOptions>();
  auto* read = app.add_subcommand("read", "Print samples of one magnetometer as CSV (fields in uT).");
  read->add_option("--config", read_opts->config, kConfigHelp);
  read->add_option("instrument", read_opts->which, "reference, monitor (the lab's monitor: section), sensor (the primary) or a sensor's name in the lab config")
      ->required();
  read->add_option("--count", read_opts->count, "Samples to print (count)")->check(CLI::Range(1, 10000000));
  read->add_option("--timeout-ms", read_opts->timeout_ms, "Longest wait for one sample (ms)")
      ->check(CLI::Range(10, 600000));
  read->callback([read_opts, &runner] { runner.run = [read_opts] { return run_read(*read_opts); }; });
}

}  // namespace helmcal::app
