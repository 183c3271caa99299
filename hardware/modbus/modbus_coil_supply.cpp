#include "hardware/modbus/modbus_coil_supply.hpp"

#include <fmt/format.h>
#include <spdlog/logger.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "hardware/hardware_error.hpp"
#include "hardware/modbus/link_jobs.hpp"
#include "hardware/modbus/modbus_link.hpp"
#include "hardware/modbus/read_plan.hpp"
#include "hardware/modbus/register_codec.hpp"
#include "hardware/polarity.hpp"

namespace helmcal::hardware {

namespace {

using Key = std::tuple<std::string, int, RegisterTable, int>;  // link, unit, table, address: one physical register

Key key_of(const RegisterRef& r) { return {r.link, r.unit_id, r.table, r.address}; }

std::string amps(double a) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << a << " A";
  return s.str();
}

std::string channel_name(int i) { return kAxisNames[static_cast<std::size_t>(i)]; }

}  // namespace

struct ModbusCoilSupply::Impl {
  Impl(SupplyConfig c, Clock& clk, DriverLog log_sink)
      : config(resolve_registers(std::move(c))),
        plan(read_plan(config)),
        clock(clk),
        logger(driver_log_or_default(std::move(log_sink))) {
    // One connection per link, each with its own timeouts, retries, reconnect and pacing. Its
    // name in messages says which unit's port failed when there are several.
    const auto used = supply_links(config);
    for (const auto& l : used) {
      const std::string name = used.size() > 1 || l.name != kDefaultLink ? config.name + " (link " + l.name + ")" : config.name;
      const std::string key = l.name == kDefaultLink ? "supply.link" : "supply.links." + l.name;
      links.emplace(l.name, std::make_unique<ModbusLink>(l.config, name, key, logger));
    }
  }

  const SupplyConfig config;  // every register's link and unit explicit (resolve_registers)
  const ReadPlan plan;        // which reads make one poll of the readbacks (and the statuses they hold)
  Clock& clock;  // ramp pacing and the readback settle wait
  const DriverLog logger;  // retries, reconnects, what could not be made safe
  mutable std::mutex mutex;  // one request at a time, on any link, from any thread
  std::map<std::string, std::unique_ptr<ModbusLink>> links;

  ModbusLink& link(const RegisterRef& r) { return *links.at(r.link); }
  const ModbusLink& link(const RegisterRef& r) const { return *links.at(r.link); }

  // "Modbus TCP 127.0.0.1:1502", or "x: Modbus RTU /dev/ttyUSB0 ..., y: ..." with several links.
  std::string links_text() const {
    if (links.size() == 1) return links.begin()->second->describe();
    std::string out;
    for (const auto& [name, l] : links) out += (out.empty() ? "" : ", ") + name + ": " + l->describe();
    return out;
  }
  bool configured = false;
  bool active = false;
  bool ever_active = false;  // this driver turned the outputs on at least once
  Vec3 setpoint_a = Vec3::Zero();
  Vec3 settled_a = Vec3::Zero();  // the readback that ended the last set_currents
  std::array<int, 3> polarity_sign{1, 1, 1};

  // Keep-alive for the device watchdog.
  std::thread keepalive;
  std::mutex keepalive_mutex;
  std::condition_variable keepalive_cv;
  bool keepalive_stop = false;

  // --- register access (callers hold `mutex`) ---

  void write_switch(const SwitchRegister& sw, bool on, const std::string& what) {
    const std::uint16_t v = on ? sw.on_value : sw.off_value;
    const auto& r = sw.ref;
    if (r.table == RegisterTable::coil) {
      link(r).write_coil(r.unit_id, r.address, v != 0, what);
    } else {
      const std::uint16_t w[1] = {v};
      link(r).write_registers(r.unit_id, r.address, w, false, what);
    }
  }

  bool read_switch(const SwitchRegister& sw, const std::string& what) {
    const auto& r = sw.ref;
    if (is_bit_table(r.table)) return link(r).read_bit(r.unit_id, r.table, r.address, what) == (sw.on_value != 0);
    return link(r).read_registers(r.unit_id, r.table, r.address, 1, what)[0] == sw.on_value;
  }

  // Output enables, deduplicated: a supply with one enable for all channels gets one write.
  // Each link's on its own strand (all at once).
  void write_outputs(const std::set<int>& channels, bool on) {
    std::set<Key> done;
    LinkJobs jobs;
    for (int i : channels) {
      const auto& sw = config.channels[i].output_enable;
      if (!done.insert(key_of(sw.ref)).second) continue;
      jobs.add(sw.ref.link, [this, &sw, on, i] { write_switch(sw, on, channel_name(i) + " output enable"); });
    }
    jobs.run();
  }

  void write_setpoint(int i, double signed_a) {
    const auto& ch = config.channels[i];
    const double value_a = ch.polarity ? std::abs(signed_a) : signed_a;
    RegisterWords w;
    try {
      w = encode_counts(value_a / ch.setpoint.scale_a_per_count, ch.setpoint.type, ch.setpoint.word_order);
    } catch (const std::range_error& e) {
      throw LimitError(config.name + ": " + channel_name(i) + " setpoint " + amps(signed_a) +
                       " cannot be written as " + std::string(to_string(ch.setpoint.type)) + " (" + e.what() +
                       "): check supply.channels." + channel_name(i) + ".setpoint in " + config.source);
    }
    link(ch.setpoint.ref).write_registers(ch.setpoint.ref.unit_id, ch.setpoint.ref.address,
                         std::span<const std::uint16_t>(w.words.data(), static_cast<std::size_t>(w.count)),
                         ch.setpoint.write_multiple, channel_name(i) + " setpoint");
  }

  double readback_amps(int i, std::span<const std::uint16_t> words) const {
    const auto& rb = config.channels[i].readback;
    const double a = decode_counts(words, rb.type, rb.word_order) * rb.scale_a_per_count;
    return config.channels[i].polarity ? std::abs(a) * polarity_sign[i] : a;
  }

  double read_readback(int i) {
    const auto& rb = config.channels[i].readback;
    const auto words = link(rb.ref).read_registers(rb.ref.unit_id, rb.ref.table, rb.ref.address, register_count(rb.type),
                                                   channel_name(i) + " readback");
    return readback_amps(i, words);
  }

  // The named fault bits set in one status register's value.
  void add_faults(const StatusRegister& st, std::uint16_t bits, std::vector<std::string>& faults) const {
    for (const auto& f : st.faults) {
      if (bits & (1u << f.bit)) {
        faults.push_back(f.name + " (unit " + std::to_string(st.ref.unit_id) +
                         (links.size() > 1 ? ", " + link(st.ref).describe() : std::string()) + ")");
      }
    }
  }

  // One poll: the blocks of the plan that hold the readback of a channel in `channels`, each link's
  // on its own strand (all at once). Fills rb(i) for every channel those blocks hold, and `faults`
  // from the status registers they hold; returns those status registers (checked by this poll).
  std::set<Key> poll(const std::set<int>& channels, Vec3& rb, std::vector<std::string>& faults) {
    std::set<int> wanted;
    for (int i : channels) wanted.insert(plan.block_of[static_cast<std::size_t>(i)]);
    std::vector<std::vector<std::uint16_t>> words(plan.blocks.size());
    LinkJobs jobs;
    for (int b : wanted) {
      const ReadBlock& block = plan.blocks[static_cast<std::size_t>(b)];
      std::string what;
      for (int i : block.readbacks) what += (what.empty() ? "" : ", ") + channel_name(i) + " readback";
      for (int i : block.statuses) what += ", " + channel_name(i) + " status";
      jobs.add(block.start.link, [this, &block, &out = words[static_cast<std::size_t>(b)], what] {
        const auto& r = block.start;
        out = link(r).read_registers(r.unit_id, r.table, r.address, block.count, what);
      });
    }
    jobs.run();
    std::set<Key> checked;
    for (int b : wanted) {
      const ReadBlock& block = plan.blocks[static_cast<std::size_t>(b)];
      const auto& w = words[static_cast<std::size_t>(b)];
      auto at = [&](const RegisterRef& r, int count) {
        return std::span<const std::uint16_t>(w.data() + (r.address - block.start.address), static_cast<std::size_t>(count));
      };
      for (int i : block.readbacks) {
        const auto& reg = config.channels[i].readback;
        rb(i) = readback_amps(i, at(reg.ref, register_count(reg.type)));
      }
      for (int i : block.statuses) {
        const auto& st = *config.channels[i].status;
        add_faults(st, at(st.ref, 1)[0], faults);
        checked.insert(key_of(st.ref));
      }
    }
    return checked;
  }

  Vec3 read_all() {
    Vec3 v = Vec3::Zero();
    std::vector<std::string> ignored;  // the caller reads the faults if it needs them
    (void)poll({0, 1, 2}, v, ignored);
    return v;
  }

  // The status registers of `channels` not in `checked`, each read on its own, each link's at once.
  std::vector<std::string> read_faults(const std::set<Key>& checked = {}, const std::set<int>& channels = {0, 1, 2}) {
    std::set<Key> done = checked;
    std::array<std::optional<std::uint16_t>, 3> bits;
    LinkJobs jobs;
    for (int i : channels) {
      const auto& st = config.channels[i].status;
      if (!st || !done.insert(key_of(st->ref)).second) continue;
      jobs.add(st->ref.link, [this, &st, &out = bits[static_cast<std::size_t>(i)], i] {
        out = link(st->ref).read_registers(st->ref.unit_id, st->ref.table, st->ref.address, 1,
                                           channel_name(i) + " status")[0];
      });
    }
    jobs.run();
    std::vector<std::string> faults;
    for (int i = 0; i < 3; ++i) {
      if (bits[static_cast<std::size_t>(i)]) add_faults(*config.channels[i].status, *bits[static_cast<std::size_t>(i)], faults);
    }
    return faults;
  }

  void throw_faults(const std::vector<std::string>& faults, const std::string& when) const {
    if (faults.empty()) return;
    std::string list;
    for (const auto& f : faults) list += (list.empty() ? "" : ", ") + f;
    throw HardwareError(config.name + " (" + links_text() + ") reports " + list + " " + when +
                        ": check the coils, the interlock and the supply's front panel, then run again");
  }

  // Reads the status registers of `channels` a poll has not just read (`checked`) and throws if a
  // fault is set.
  void throw_if_faulted(const std::string& when, const std::set<Key>& checked = {},
                        const std::set<int>& channels = {0, 1, 2}) {
    throw_faults(read_faults(checked, channels), when);
  }

  // How long one ramp step takes at least: supply.ramp_step_ms, or the pace of the slowest link a
  // setpoint of `changing` is written on. A step cannot be written sooner than its link allows,
  // so sizing it for ramp_step_ms alone would only make the first step small (at 8 requests per
  // second and 20 ms steps, 16 % of what the slew limit allows in the time the write takes).
  Clock::Duration ramp_step(const std::array<bool, 3>& changing) const {
    Clock::Duration step = config.ramp_step;
    for (int i = 0; i < 3; ++i) {
      if (!changing[static_cast<std::size_t>(i)]) continue;
      const double rate = link(config.channels[i].setpoint.ref).config().max_requests_per_s;
      if (rate > 0) {
        step = std::max(step, std::chrono::duration_cast<Clock::Duration>(std::chrono::duration<double>(1.0 / rate)));
      }
    }
    return step;
  }

  // Steps the setpoints from where they are to `to_a` at the slew limit. Each step goes as far as
  // the time elapsed since the ramp began allows (plus one step, the first step's own share), so
  // the limit holds however long the writes take. A step is ramp_step_ms or, on a paced link
  // (max_requests_per_s), the link's interval, whichever is longer. The writes of one step go out
  // on every link at once. Channels whose value does not change are not written. With
  // `unreachable`, a channel whose write fails is recorded there and left out of the rest of the
  // ramp instead of ending it (the way down when one unit of several is gone).
  void ramp(const Vec3& to_a, std::set<int>* unreachable = nullptr) {
    const Vec3 from = setpoint_a;
    const double span_a = (to_a - from).cwiseAbs().maxCoeff();
    if (span_a == 0) return;
    const double slew = config.limits.max_slew_a_per_s;
    const Clock::Duration step = ramp_step({to_a(0) != from(0), to_a(1) != from(1), to_a(2) != from(2)});
    const double step_s = std::chrono::duration<double>(step).count();
    const auto start = clock.now();
    // Step k (1-based) of the count-based ramp ends exactly at k * step; rounding down the
    // fraction to a whole step keeps the writes on that grid when the writes take no time.
    const int steps = std::max(1, static_cast<int>(std::ceil(span_a / (slew * step_s) - 1e-9)));
    int k = 0;
    while (k < steps) {
      const double elapsed_s = std::chrono::duration<double>(clock.now() - start).count();
      k = std::clamp(static_cast<int>(std::floor(elapsed_s / step_s + 1e-9)) + 1, k + 1, steps);
      const Vec3 s = k == steps ? to_a : Vec3(from + (to_a - from) * (static_cast<double>(k) / steps));
      std::array<std::string, 3> failed;  // each strand writes its own channel's entry
      LinkJobs jobs;
      for (int i = 0; i < 3; ++i) {
        if (s(i) == setpoint_a(i) || (unreachable && unreachable->count(i))) continue;
        jobs.add(config.channels[i].setpoint.ref.link, [this, i, &s, &failed, unreachable] {
          try {
            write_setpoint(i, s(i));
            setpoint_a(i) = s(i);
          } catch (const std::exception& e) {
            if (!unreachable) throw;
            failed[static_cast<std::size_t>(i)] = e.what();
          }
        });
      }
      jobs.run();
      for (int i = 0; i < 3; ++i) {
        if (failed[static_cast<std::size_t>(i)].empty()) continue;
        unreachable->insert(i);
        logger->error("{}: could not zero channel {} ({}); the other channels ramp on", config.name, channel_name(i),
                      failed[static_cast<std::size_t>(i)]);
      }
      if (k < steps) clock.sleep_for(step);
    }
  }

  // Polls the readback of every channel in `channels` until `ok(channel, reading)` holds for all
  // of them (true), or supply.settle_timeout_ms has passed (false); `rb` keeps the last readings.
  // With `when`, a fault bit set in a status register the poll reads ends it at once (the blocks
  // of supply.block_reads carry the status with the readback); `checked` gets those registers.
  template <typename Ok>
  bool poll_readback(const std::set<int>& channels, Ok ok, Vec3& rb, const std::string* when = nullptr,
                     std::set<Key>* checked = nullptr) {
    const auto deadline = clock.now() + config.settle_timeout;
    while (true) {
      std::vector<std::string> faults;
      const std::set<Key> read = poll(channels, rb, faults);
      if (when) throw_faults(faults, *when);
      if (checked) *checked = read;
      bool all = true;
      for (int i : channels) all = all && ok(i, rb(i));
      if (all) return true;
      if (clock.now() >= deadline) return false;
      clock.sleep_for(config.poll_interval);
    }
  }

  // Polls the readback until every channel in `channels` is within tolerance of its setpoint; a
  // fault the polled status registers show ends it at once, unless `check_faults` is false
  // (activation, which acknowledges faults latched before it). Returns the status registers the
  // last poll read (checked) and the readings.
  std::set<Key> settle(const std::set<int>& channels, const std::string& when, Vec3* readings = nullptr,
                       bool check_faults = true) {
    Vec3 rb = Vec3::Zero();
    std::set<Key> checked;
    const double tolerance_a = config.limits.readback_tolerance_a;
    if (poll_readback(channels, [&](int i, double r) { return std::abs(r - setpoint_a(i)) <= tolerance_a; }, rb,
                      check_faults ? &when : nullptr, &checked)) {
      if (readings) *readings = rb;
      return checked;
    }
    throw_if_faulted(when);
    std::string detail;
    for (int i : channels) {
      if (std::abs(rb(i) - setpoint_a(i)) > config.limits.readback_tolerance_a) {
        detail += (detail.empty() ? "" : "; ") + channel_name(i) + " reads " + amps(rb(i)) + " for " +
                  amps(setpoint_a(i));
      }
    }
    throw HardwareError(config.name + " (" + links_text() + "): readback not within " +
                        amps(config.limits.readback_tolerance_a) + " " + when + " after " +
                        std::to_string(config.settle_timeout.count()) + " ms: " + detail +
                        ": check the coil wiring (open circuit?), the supply's voltage limit, and "
                        "supply.settle_timeout_ms against the coils' L/R time");
  }

  // A polarity relay is switched only once its coil carries no current. "Within the readback
  // tolerance of zero" is not enough: the tolerance is what a settled setpoint may differ by, and
  // the reading has an error of its own, so a channel that reads 9.9 mA against a 10 mA tolerance
  // may still carry 10.2 mA (the simulated relay board, which logs every switch above its 10 mA
  // threshold, caught exactly that). With the output off the coil's current decays to zero, so
  // wait for a reading under half the tolerance: the other half is the reading's own error.
  std::set<Key> wait_for_zero_current(const std::set<int>& channels, const std::string& when, bool check_faults = true) {
    const double zero_a = 0.5 * config.limits.readback_tolerance_a;
    Vec3 rb = Vec3::Zero();
    std::set<Key> checked;
    if (poll_readback(channels, [&](int, double r) { return std::abs(r) <= zero_a; }, rb,
                      check_faults ? &when : nullptr, &checked)) {
      return checked;
    }
    throw_if_faulted(when);
    std::string detail;
    for (int i : channels) {
      if (std::abs(rb(i)) > zero_a) detail += (detail.empty() ? "" : "; ") + channel_name(i) + " reads " + amps(rb(i));
    }
    throw HardwareError(config.name + " (" + links_text() + "): current not under " + amps(zero_a) +
                        " with the output off " + when + " after " + std::to_string(config.settle_timeout.count()) +
                        " ms: " + detail + ": the polarity relays were not switched; check that the output really "
                        "turns off (front panel) and supply.settle_timeout_ms against the coils' L/R time");
  }

  void check_request(const Vec3& target_a) const {
    for (int i = 0; i < 3; ++i) {
      const double t = target_a(i);
      const auto& ch = config.channels[i];
      if (!std::isfinite(t)) {
        throw LimitError(config.name + ": " + channel_name(i) + " current is not a number: nothing was written");
      }
      if (std::abs(t) > config.limits.max_current_a) {
        throw LimitError(config.name + ": " + channel_name(i) + " current " + amps(t) + " is over the limit of " +
                         amps(config.limits.max_current_a) + " (supply.limits.max_current_a in " + config.source +
                         "): nothing was written; lower the field or check the coil matrix");
      }
      if (t < 0 && !ch.polarity && !is_signed(ch.setpoint.type)) {
        throw LimitError(config.name + ": " + channel_name(i) + " current " + amps(t) +
                         " is negative, but its setpoint is " + std::string(to_string(ch.setpoint.type)) +
                         " and the map has no polarity register: nothing was written; add "
                         "supply.channels." + channel_name(i) + ".polarity (docs/modbus.md)");
      }
    }
  }

  std::set<int> reversing(const Vec3& target_a) const {
    const std::array<bool, 3> has_relay{config.channels[0].polarity.has_value(), config.channels[1].polarity.has_value(),
                                        config.channels[2].polarity.has_value()};
    return reversing_channels(has_relay, polarity_sign, target_a);
  }

  CommandedCurrents command_currents(const Vec3& target_a) {
    if (!active || !reversing(target_a).empty()) {
      set_currents(target_a);
      return {settled_a, std::nullopt};
    }
    check_request(target_a);
    ramp(target_a);
    const Clock::SteadyTime written = clock.now();
    // One poll, not a wait: the readback blocks with the statuses they hold, then the statuses no
    // block holds. A fault shows here as it would in set_currents' first poll.
    Vec3 rb = Vec3::Zero();
    std::vector<std::string> faults;
    const std::set<Key> checked = poll({0, 1, 2}, rb, faults);
    throw_faults(faults, "after the change");
    throw_if_faulted("after the change", checked);
    return {rb, written};
  }

  void set_currents(const Vec3& target_a) {
    check_request(target_a);
    if (!active) {
      throw HardwareError(config.name + ": outputs are not active: activate() the supply before setting currents");
    }
    // No status read before the change: a fault latched since the last change shows in the first
    // poll after this one's writes (the status registers in its blocks, the others read after the
    // ramp), and a protection trip also turns the output off, which the readback shows (the Riden:
    // register 16 OVP/OCP with 18 output enable off and 11 I-OUT at zero; docs/modbus.md). Until
    // then nothing is written but setpoints; no output goes on again before the statuses are read.
    // Polarity relays are switched only at zero current with the output off: find the channels
    // that must change direction, and those sharing an output enable with them (the same register
    // of the same unit on the same link: three Riden units each have their own register 18).
    const std::set<int> flip = reversing(target_a);
    std::set<int> all{0, 1, 2};
    if (!flip.empty()) {
      std::set<int> zeroed = flip;
      for (int i : all) {
        for (int f : flip) {
          if (key_of(config.channels[i].output_enable.ref) == key_of(config.channels[f].output_enable.ref)) {
            zeroed.insert(i);
          }
        }
      }
      Vec3 intermediate = target_a;
      for (int i : zeroed) intermediate(i) = 0;
      ramp(intermediate);
      settle(zeroed, "before switching polarity");
      write_outputs(zeroed, false);
      const std::set<Key> checked = wait_for_zero_current(flip, "before switching polarity");
      for (int i : flip) {
        const int sign = target_a(i) > 0 ? 1 : -1;
        write_switch(*config.channels[i].polarity, sign < 0, channel_name(i) + " polarity");
        polarity_sign[i] = sign;
      }
      // Switching an output on acknowledges a latched trip on some devices (the simulated supply,
      // the Riden): every status is read first, or the trip would pass unseen.
      throw_if_faulted("before switching the outputs on again", checked, zeroed);
      write_outputs(zeroed, true);
    }
    ramp(target_a);
    const std::set<Key> checked = settle(all, "after the ramp", &settled_a);
    throw_if_faulted("after the change", checked);
  }

  void activate() {
    if (!configured) configure();
    const auto before = read_faults();
    for (const auto& f : before) logger->warn("{}: {} was latched before activation", config.name, f);
    // The device may still drive current (a previous run that died, someone at the front panel):
    // ramp down from what it measures, then outputs off and wait for the coils to reach zero, so
    // that the polarity relays below never switch under current.
    if (!active) {
      const Vec3 rb = read_all();
      for (int i = 0; i < 3; ++i) {
        setpoint_a(i) = std::abs(rb(i)) > config.limits.readback_tolerance_a
                            ? std::clamp(rb(i), -config.limits.max_current_a, config.limits.max_current_a)
                            : 0.0;
      }
    }
    ramp(Vec3::Zero());
    LinkJobs zero;
    for (int i = 0; i < 3; ++i) {
      zero.add(config.channels[i].setpoint.ref.link, [this, i] {
        write_setpoint(i, 0.0);
        setpoint_a(i) = 0.0;
      });
    }
    zero.run();
    active = false;
    write_outputs({0, 1, 2}, false);
    settle({0, 1, 2}, "with the outputs off, before activation", nullptr, false);
    if (config.watchdog) {
      const auto& w = *config.watchdog;
      const std::uint16_t v[1] = {static_cast<std::uint16_t>(std::lround(w.timeout.count() / w.ms_per_count))};
      link(w.ref).write_registers(w.ref.unit_id, w.ref.address, v, false, "watchdog timeout");
    }
    std::set<int> with_relay;
    for (int i = 0; i < 3; ++i) {
      if (config.channels[i].polarity) with_relay.insert(i);
    }
    if (!with_relay.empty()) wait_for_zero_current(with_relay, "before resetting the polarity relays", false);
    for (int i : with_relay) {
      write_switch(*config.channels[i].polarity, false, channel_name(i) + " polarity");
      polarity_sign[i] = 1;
    }
    write_outputs({0, 1, 2}, true);
    active = true;
    ever_active = true;
    settled_a = Vec3::Zero();
    try {
      throw_if_faulted("after turning the outputs on");
    } catch (...) {
      safe_zero();
      throw;
    }
  }

  void configure() {
    for (auto& [name, l] : links) l->connect();
    check_identity();
    // The device answers for every unit id of the map: read each channel's readback once.
    for (int i = 0; i < 3; ++i) (void)read_readback(i);
    configured = true;
  }

  // Before anything is written: a map for one model on another scales every current wrong (the
  // RD6006 preset on an RD6012 writes 3 A as 30 A), so the device must say it is what the map is.
  void check_identity() {
    std::set<Key> done;
    for (int i = 0; i < 3; ++i) {
      const auto& id = config.channels[i].identify;
      if (!id || !done.insert(key_of(id->ref)).second) continue;
      const auto& r = id->ref;
      const long found = link(r).read_registers(r.unit_id, r.table, r.address, 1, channel_name(i) + " " + id->name)[0];
      if (id->accepts(found)) {
        check_serial(i);
        continue;
      }
      const auto fits = presets_accepting(config.preset_dir, r.table, r.address, found);
      std::string hint = "no preset in " + (config.preset_dir.empty() ? std::string("config/presets") : config.preset_dir) +
                         " accepts it: check the device, or write a register map for it (docs/modbus.md)";
      if (!fits.empty()) {
        hint = "use register_map: presets/" + fits.front();
        for (std::size_t k = 1; k < fits.size(); ++k) hint += " or presets/" + fits[k];
      }
      throw LimitError(fmt::format("{}: {} unit {} {} {} reads {} {}, but the register map ({}) expects {}: nothing was "
                                   "written; {}",
                                   link(r).name(), link(r).describe(), r.unit_id, to_string(r.table), r.address,
                                   id->name, found, config.source, id->expected_text(), hint));
    }
  }

  std::string read_serial(int i) {
    const auto& id = *config.channels[i].identify;
    const auto& r = id.ref;
    const auto words = link(r).read_registers(r.unit_id, r.table, id.serial_number_address, 2,
                                              channel_name(i) + " serial number");
    return serial_number_text(words[0], words[1]);
  }

  // The unit on this channel's link must be the one the lab config's identify: section names: with
  // three units of one model, a swapped cable passes the model check and drives the wrong coil.
  void check_serial(int i) {
    const auto& id = *config.channels[i].identify;
    if (id.expect_serial.empty() || id.serial_number_address < 0) return;
    const std::string found = read_serial(i);
    if (found == id.expect_serial) return;
    std::string whose;
    for (int j = 0; j < 3; ++j) {
      const auto& other = config.channels[j].identify;
      if (j != i && other && other->expect_serial == found) whose = channel_name(j);
    }
    const auto& r = id.ref;
    throw LimitError(fmt::format(
        "{}: {} unit {} reports serial number {}, but identify.{}.serial_number in the lab config is {}{}: nothing "
        "was written. Put each unit's cable back in its own USB socket, or correct the link devices (`helmcal "
        "identify --config ...` shows which unit answers on which link)",
        link(r).name(), link(r).describe(), r.unit_id, found, channel_name(i), id.expect_serial,
        whose.empty() ? std::string(" (a unit the config does not name)")
                      : " (identify." + whose + "'s unit: the units of " + channel_name(i) + " and " + whose +
                            " are on each other's ports)"));
  }

  std::vector<UnitIdentity> identify_units() {
    std::vector<UnitIdentity> out;
    for (int i = 0; i < 3; ++i) {
      const auto& id = config.channels[i].identify;
      if (!id) continue;
      const auto& r = id->ref;
      UnitIdentity u;
      u.channel = channel_name(i);
      u.link = link(r).describe();
      u.unit_id = r.unit_id;
      u.model_name = id->name;
      u.model_expected = id->expected_text();
      u.expect_serial = id->expect_serial;
      try {
        if (!link(r).connected()) link(r).connect();
        u.model_id = link(r).read_registers(r.unit_id, r.table, r.address, 1, u.channel + " " + id->name)[0];
        u.model_accepted = id->accepts(u.model_id);
        if (id->serial_number_address >= 0) u.serial_number = read_serial(i);
        if (id->firmware_address >= 0) {
          const auto fw = link(r).read_registers(r.unit_id, r.table, id->firmware_address, 1, u.channel + " firmware");
          u.firmware = fmt::format("{:g}", fw[0] * id->firmware_scale);
        }
      } catch (const HardwareError& e) {
        u.error = e.what();  // one unit that does not answer must not hide the others
      }
      out.push_back(std::move(u));
    }
    return out;
  }

  std::vector<RelayAtRest> polarity_relays() const {
    std::vector<RelayAtRest> out;
    for (int i = 0; i < 3; ++i) {
      const auto& p = config.channels[i].polarity;
      if (!p) continue;
      out.push_back({i, channel_name(i),
                     fmt::format("{} {} of unit {} on {}", to_string(p->ref.table), p->ref.address, p->ref.unit_id,
                                 link(p->ref).describe())});
    }
    return out;
  }

  // A relay switches only at rest, as the driver's own flips do (ramp to zero, output off): the
  // click test must not be the one place that switches a relay under current.
  void set_relay_at_rest(int i, bool reversed) {
    const auto& p = config.channels[i].polarity;
    if (!p) throw LimitError(config.name + ": channel " + channel_name(i) + " has no polarity relay in the register map");
    if (!configured) throw LimitError(config.name + ": configure the supply before clicking a relay");
    if (active) {
      throw LimitError(config.name + ": the outputs are on: a polarity relay is switched only at rest (zero current, "
                                     "outputs off); nothing was written");
    }
    const auto& ch = config.channels[i];
    if (read_switch(ch.output_enable, channel_name(i) + " output enable")) {
      throw LimitError(fmt::format("{}: the {} output is on: turn it off (front panel) before the relay test; nothing "
                                   "was written",
                                   config.name, channel_name(i)));
    }
    const double rb = std::abs(read_readback(i));
    if (rb > config.limits.readback_tolerance_a) {
      throw LimitError(fmt::format("{}: {} reads {} A, not at rest: a relay is never switched under current; nothing "
                                   "was written",
                                   config.name, channel_name(i), rb));
    }
    write_switch(*p, reversed, channel_name(i) + " polarity");
    polarity_sign[i] = reversed ? -1 : 1;
  }

  // Best effort, never throws: every channel that can be reached ramps down at the slew limit
  // (one unit of several gone does not cut or strand the others), then every output enable that
  // answers goes off. What could not be reached is named, for the operator to switch off by hand.
  void safe_zero() noexcept {
    std::set<int> unreachable;
    try {
      ramp(Vec3::Zero(), &unreachable);
    } catch (const std::exception& e) {
      logger->error("{}: ramp to zero failed ({})", config.name, e.what());
    }
    std::set<Key> done;
    for (int i = 0; i < 3; ++i) {
      const auto& sw = config.channels[i].output_enable;
      if (!done.insert(key_of(sw.ref)).second) continue;
      try {
        write_switch(sw, false, channel_name(i) + " output enable");
      } catch (const std::exception& e) {
        unreachable.insert(i);
        logger->error("{}: could not turn the {} output off: {}", config.name, channel_name(i), e.what());
      }
    }
    for (int i : unreachable) {
      logger->error("{}: channel {} ({}) may still drive {}: turn it off at the supply's front panel", config.name,
                    channel_name(i), link(config.channels[i].setpoint.ref).describe(), amps(setpoint_a(i)));
    }
    active = false;
  }

  // A driver that never turned the outputs on does not know what the device drives: the guardian's,
  // connecting after helmcal died mid-sweep. Start the ramp from what the device measures, so the
  // coils are ramped down at the slew limit instead of cut at once; then leave every setpoint at
  // zero. A channel with a polarity relay reads as a magnitude (its sign is unknown here) and its
  // setpoint is a magnitude too: the ramp is right and the relay is never touched.
  void zero_from_device() noexcept {
    try {
      const Vec3 rb = read_all();
      for (int i = 0; i < 3; ++i) {
        setpoint_a(i) = std::abs(rb(i)) > config.limits.readback_tolerance_a
                            ? std::clamp(rb(i), -config.limits.max_current_a, config.limits.max_current_a)
                            : 0.0;
      }
    } catch (const std::exception& e) {
      logger->warn("{}: could not read what the device drives ({}); zeroing at once", config.name, e.what());
    }
    safe_zero();
    for (int i = 0; i < 3; ++i) {
      try {
        write_setpoint(i, 0.0);
        setpoint_a(i) = 0.0;
      } catch (const std::exception& e) {
        logger->error("{}: could not zero channel {}: {}", config.name, channel_name(i), e.what());
      }
    }
  }

  void start_keepalive() {
    if (!config.watchdog || config.watchdog->timeout.count() == 0 || keepalive.joinable()) return;
    keepalive_stop = false;
    const auto interval = std::max(std::chrono::milliseconds(5), config.watchdog->timeout / 4);
    keepalive = std::thread([this, interval] {
      std::unique_lock lk(keepalive_mutex);
      while (!keepalive_cv.wait_for(lk, interval, [this] { return keepalive_stop; })) {
        std::unique_lock link_lock(mutex, std::try_to_lock);
        if (!link_lock.owns_lock()) continue;  // a request is in progress: that feeds it too
        // Real time, not `clock`: the device's watchdog counts real time, and so does the link.
        const auto& w = config.watchdog->ref;
        if (!active || std::chrono::steady_clock::now() - link(w).last_success() < interval) continue;
        try {
          (void)link(w).read_registers(w.unit_id, w.table, w.address, 1, "watchdog keep-alive");
        } catch (const std::exception& e) {
          logger->warn("{}: watchdog keep-alive failed: {}", config.name, e.what());
        }
      }
    });
  }

  void stop_keepalive() noexcept {
    {
      std::lock_guard lk(keepalive_mutex);
      keepalive_stop = true;
    }
    keepalive_cv.notify_all();
    if (keepalive.joinable()) keepalive.join();
  }
};

ModbusCoilSupply::ModbusCoilSupply(SupplyConfig config, Clock& clock, DriverLog log)
    : impl_(std::make_unique<Impl>(std::move(config), clock, std::move(log))) {}

ModbusCoilSupply::~ModbusCoilSupply() {
  if (impl_->active) deactivate();
  impl_->stop_keepalive();
}

std::string ModbusCoilSupply::describe() const {
  std::set<int> units;
  for (const auto& ch : impl_->config.channels) units.insert(ch.unit_id);
  std::string u;
  for (int id : units) u += (u.empty() ? "" : ",") + std::to_string(id);
  return impl_->config.name + ", " + impl_->links_text() + " unit" + (units.size() > 1 ? "s " : " ") + u;
}

const SupplyLimits& ModbusCoilSupply::limits() const { return impl_->config.limits; }

void ModbusCoilSupply::configure() {
  std::lock_guard lock(impl_->mutex);
  impl_->configure();
}

void ModbusCoilSupply::activate() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->activate();
  }
  impl_->start_keepalive();
}

void ModbusCoilSupply::deactivate() noexcept {
  impl_->stop_keepalive();
  try {
    std::lock_guard lock(impl_->mutex);
    if (!impl_->configured) return;  // never touched the device
    if (!impl_->active && !impl_->ever_active) {
      impl_->zero_from_device();
    } else {
      impl_->safe_zero();
    }
  } catch (...) {
    // safe_zero does not throw; the lock cannot fail here. Nothing may escape the safe state.
  }
}

void ModbusCoilSupply::set_currents(const Vec3& current_a) {
  std::lock_guard lock(impl_->mutex);
  impl_->set_currents(current_a);
}

CommandedCurrents ModbusCoilSupply::command_currents(const Vec3& current_a) {
  std::lock_guard lock(impl_->mutex);
  return impl_->command_currents(current_a);
}

Vec3 ModbusCoilSupply::read_currents() {
  std::lock_guard lock(impl_->mutex);
  return impl_->read_all();
}

Vec3 ModbusCoilSupply::settled_currents() {
  std::lock_guard lock(impl_->mutex);
  return impl_->settled_a;
}

SupplyStatus ModbusCoilSupply::status() {
  std::lock_guard lock(impl_->mutex);
  SupplyStatus s;
  s.outputs_on = true;
  for (int i = 0; i < 3; ++i) {
    s.outputs_on = s.outputs_on && impl_->read_switch(impl_->config.channels[i].output_enable, channel_name(i) + " output enable");
  }
  s.setpoint_a = impl_->setpoint_a;
  s.readback_a = impl_->read_all();
  s.faults = impl_->read_faults();
  return s;
}

std::vector<UnitIdentity> ModbusCoilSupply::identify_units() {
  std::lock_guard lock(impl_->mutex);
  return impl_->identify_units();
}

std::vector<RelayAtRest> ModbusCoilSupply::polarity_relays() {
  std::lock_guard lock(impl_->mutex);
  return impl_->polarity_relays();
}

void ModbusCoilSupply::set_relay_at_rest(int channel, bool reversed) {
  std::lock_guard lock(impl_->mutex);
  impl_->set_relay_at_rest(channel, reversed);
}

ModbusCoilSupply::LinkStats ModbusCoilSupply::link_stats() const {
  std::lock_guard lock(impl_->mutex);
  LinkStats total;
  for (const auto& [name, l] : impl_->links) {
    total.requests += l->requests();
    total.failures += l->failures();
    total.reconnects += l->reconnects();
  }
  return total;
}

}  // namespace helmcal::hardware
