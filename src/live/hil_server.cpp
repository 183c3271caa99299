#include "live/hil_server.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <set>

#include "hardware/hardware_error.hpp"
#include "live/hil_ambient.hpp"
#include "live/hil_feed.hpp"
#include "live/token.hpp"
#include "sequencer/hil_protocol.hpp"

namespace helmcal::live {
namespace {

namespace hil = sequencer::hil;
using hardware::Vec3;

double seconds_of(Clock::Duration d) { return std::chrono::duration<double>(d).count(); }

// How long the serving thread waits for a line before it looks at the samples to push and the
// client's silence again.
constexpr std::chrono::milliseconds kPollInterval{2};
// The rate check looks at this many applied sets and allows this much over the budget: a client
// at the budget's rate may send two close together (its own scheduling, the network) without a
// refusal; one that keeps above it is refused.
constexpr std::size_t kRateWindow = 16;
constexpr double kRateTolerance = 0.05;
// Under cancel, a held field whose d has not been renewed for this long is said so once in the log.
constexpr std::chrono::seconds kAmbientStale{1};

// What one serving run knows across its clients.
struct Serving {
  const sequencer::EngineLab& lab;
  const HilServeOptions& options;
  spdlog::logger& log;
  InstrumentFeed sensor;
  InstrumentFeed reference;
  Clock::SteadyTime origin;
  Clock::WallTime wall_origin;
  HilOutcome outcome;
  std::string last_error;
  bool outputs_on = false;
  std::optional<Vec3> applied_a;  // the currents of the last applied set; none at zero
  // The monitor, with a baseline to make d of its samples (docs/hil.md, "The ambient field").
  std::unique_ptr<InstrumentFeed> monitor;
  std::optional<HilAmbient> ambient;
  long monitor_seen = -1;
  bool beyond_threshold = false;  // watch: said once per excursion
  bool stale_said = false;        // cancel: said once per stretch without a usable sample

  Serving(const sequencer::EngineLab& l, const HilServeOptions& o)
      : lab(l), options(o), log(*o.log), sensor(*l.sensor), reference(*l.reference), origin(o.clock->now()),
        wall_origin(o.clock->wall_now()) {
    if (l.monitor && o.ambient.baseline) {
      monitor = std::make_unique<InstrumentFeed>(*l.monitor);
      ambient.emplace(*o.ambient.baseline, o.ambient.policy.filter_s, o.ambient.settle);
      ambient->coils_commanded(o.clock->now(), Vec3::Zero());
    }
  }

  bool cancelling() const { return ambient && options.ambient.policy.mode == sequencer::AmbientPolicy::Mode::cancel; }

  // The monitor's samples so far into d. Called at every poll and before the coils are commanded,
  // so that each sample is made with the currents it was taken at.
  void take_monitor() {
    if (!ambient) return;
    for (const FeedSample& f : monitor->take_after(monitor_seen)) {
      monitor_seen = f.number;
      if (ambient->add(f.sample)) stale_said = false;
    }
    if (ambient->empty()) return;
    const double d_ut = ambient->value_ut().norm();
    const double threshold_ut = options.ambient.policy.threshold_ut;
    if (options.ambient.policy.mode == sequencer::AmbientPolicy::Mode::watch && d_ut > threshold_ut &&
        !beyond_threshold) {
      log.warn("hil: the ambient field moved {:.3f} uT from the earth_field baseline, beyond ambient.threshold_ut "
               "{:.3f} uT, and the sets do not cancel it: `helmcal hil --ambient cancel` would (docs/ambient.md)",
               d_ut, threshold_ut);
    }
    beyond_threshold = d_ut > threshold_ut;
  }

  // The d a set takes out: the filtered one under cancel, zero otherwise.
  Vec3 cancelled_ut() {
    if (!cancelling() || ambient->empty()) return Vec3::Zero();
    const Clock::SteadyTime now = options.clock->now();
    if (applied_a && now - ambient->last_used() > kAmbientStale && !stale_said) {
      const std::string why =
          monitor->last_error().empty()
              ? fmt::format("each came within hil.monitor_settle_ms {} ms of a set: the sets come faster than that",
                            options.ambient.settle.count())
              : "the monitor: " + monitor->last_error();
      log.warn("hil: no monitor sample usable for the ambient change for {:.1f} s ({}): the sets cancel the d of "
               "then",
               seconds_of(now - ambient->last_used()), why);
      stale_said = true;
    }
    return ambient->value_ut();
  }

  std::optional<Vec3> ambient_now() const {
    if (!ambient) return std::nullopt;
    return ambient->empty() ? Vec3::Constant(std::numeric_limits<double>::quiet_NaN()) : ambient->value_ut();
  }

  double t_s(Clock::SteadyTime t) const { return seconds_of(t - origin); }
  double sample_t_s(const hardware::MagSample& m) const {
    return std::chrono::duration<double>(m.time - wall_origin).count();
  }
  bool stop_requested() const {
    return options.interrupts && (options.interrupts->abort_requested() || options.interrupts->pause_requested());
  }

  // Coils to zero, outputs off. deactivate() may be called in any state; it is the safe state.
  void zero(const std::string& why) {
    take_monitor();
    lab.supply->deactivate();
    if (ambient) ambient->coils_commanded(options.clock->now(), Vec3::Zero());
    if (outputs_on) log.info("hil: coils ramped to zero, outputs off ({})", why);
    outputs_on = false;
    applied_a.reset();
  }
};

enum class End { disconnected, timed_out, refused_token, stopped };

class ClientSession {
 public:
  // Until the client declares its rate (hello's rate_hz), the slew check takes the budget's period.
  ClientSession(Serving& s, HilConnection& c, long number)
      : s_(s), c_(c), number_(number), period_s_(1.0 / s.options.budget_hz) {}

  End run() {
    last_heard_ = s_.options.clock->now();
    const auto timeout = std::chrono::milliseconds(s_.options.client_timeout_ms);
    while (true) {
      if (s_.stop_requested()) return End::stopped;
      for (const std::string& line : c_.read_lines(kPollInterval, hil::kMaxLineBytes)) {
        received_ = s_.options.clock->now();
        if (!handle(line)) return End::refused_token;
        // Silence counts from the reply: a set the supply takes long over (a ramp from zero, a
        // polarity flip on a paced link) is not the client's silence.
        last_heard_ = s_.options.clock->now();
      }
      if (!c_.open()) return End::disconnected;
      push_samples();
      s_.take_monitor();
      if (!c_.open()) return End::disconnected;
      if (s_.options.clock->now() - last_heard_ > timeout) return End::timed_out;
    }
  }

  Clock::SteadyTime last_heard() const { return last_heard_; }

 private:
  void reply(const std::string& text) { c_.send(text); }

  void refuse(const hil::ProtocolError& e) {
    ++s_.outcome.refused;
    s_.last_error = e.message;
    reply(hil::error_reply(e));
  }

  // False when the connection is to be closed (the first message is not a hello with the token).
  bool handle(const std::string& line) {
    const hil::Parsed parsed = hil::parse_message(line);
    if (!hello_done_) {
      const auto* message = std::get_if<hil::Message>(&parsed);
      const auto* hello = message ? std::get_if<hil::Hello>(message) : nullptr;
      if (hello == nullptr || !token_matches(s_.options.token, hello->token)) {
        reply(hil::error_reply({hil::ErrorCode::token,
                                "the first message must be a hello with the run's token (printed by `helmcal hil`): "
                                "closing the connection",
                                ""}));
        s_.log.warn("hil: client {} ({}) closed: its first message was not a hello with the run's token", number_,
                    c_.peer());
        return false;
      }
      hello_done_ = true;
      s_.log.info("hil: client {} ({}) is \"{}\"{}", number_, c_.peer(), hello->client,
                  hello->rate_hz ? fmt::format(", at {:g} updates per s", *hello->rate_hz) : std::string());
      // A rate above the budget is refused before the hello is answered, so the client's first
      // reply says it.
      if (hello->rate_hz) declare_rate(*hello->rate_hz);
      reply(hil::hello_reply(s_.options.budget_hz, s_.options.client_timeout_ms, s_.options.run_dir));
      return true;
    }
    if (const auto* error = std::get_if<hil::ProtocolError>(&parsed)) {
      refuse(*error);
      return true;
    }
    std::visit([&](const auto& m) { on(m); }, std::get<hil::Message>(parsed));
    return true;
  }

  void declare_rate(double rate_hz) {
    // The budget is a computed double (24.999999999999996 for 25): a client at it is within it.
    if (rate_hz > s_.options.budget_hz * (1.0 + 1e-9)) {
      refuse({hil::ErrorCode::rate_above_budget,
              fmt::format("rate_hz {:g} is above the lab's update budget of {:.1f} per s (the supply's requests at its "
                          "links' pace): ask for {:.1f} or less",
                          rate_hz, s_.options.budget_hz, s_.options.budget_hz),
              ""});
      return;
    }
    period_s_ = 1.0 / rate_hz;
  }

  void on(const hil::Hello& h) {
    // A second hello changes the declared rate only.
    if (h.rate_hz) declare_rate(*h.rate_hz);
    reply(hil::hello_reply(s_.options.budget_hz, s_.options.client_timeout_ms, s_.options.run_dir));
  }

  void on(const hil::Set& set) {
    Clock& clock = *s_.options.clock;
    const Clock::SteadyTime received = received_;
    HilSetEvent event;
    event.client = number_;
    event.id = set.id;
    event.client_t_s = set.client_t_s;
    event.received_t_s = s_.t_s(received);
    event.field_ut = set.field_ut;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    event.written_t_s = event.applied_t_s = nan;
    event.set_a = event.read_a = Vec3::Constant(nan);
    s_.take_monitor();
    event.ambient_ut = s_.ambient_now();
    const auto refuse_set = [&](hil::ErrorCode code, const std::string& why) {
      refuse({code, why, set.id});
      event.result = hil::to_string(code);
      event.refusal = why;
      event.held_until_t_s = event.reference_t_s = event.sensor_t_s = nan;
      event.reference_ut = event.sensor_ut = Vec3::Constant(nan);
      record(event);
    };
    // Above the budget: the last kRateWindow applied sets and this one came faster than it allows.
    if (recent_.size() == kRateWindow && seconds_of(received - recent_.front()) <
                                             static_cast<double>(kRateWindow) / (s_.options.budget_hz * (1.0 + kRateTolerance))) {
      const double rate_hz = static_cast<double>(kRateWindow) / seconds_of(received - recent_.front());
      refuse_set(hil::ErrorCode::rate_above_budget,
                 fmt::format("sets at {:.1f} per s, above the lab's update budget of {:.1f} per s: nothing applied; "
                             "send at most {:.1f} per s",
                             rate_hz, s_.options.budget_hz, s_.options.budget_hz));
      return;
    }
    // ambient: cancel takes the monitor's filtered d out too: I = K^-1 (b - E_hat - d).
    const hil::ReachCheck reach =
        hil::check_reach(s_.options.reach, set.field_ut, s_.applied_a, period_s_, s_.cancelled_ut());
    if (!reach.refusal.empty()) {
      refuse_set(hil::ErrorCode::out_of_reach, reach.refusal + "; nothing applied");
      return;
    }
    // The held field's hold ends here, but its row is written only once this set is applied and
    // answered: the recorder syncs every row to disk, and that sync inside the set's path was the
    // tail of the set's latency (docs/hil.md, "Latency").
    const std::optional<HilSetEvent> ended = take_hold();
    try {
      if (!s_.outputs_on) {
        s_.lab.supply->activate();
        s_.outputs_on = true;
      }
      // The first field of a connection ramps from where the coils are and waits for them to
      // settle; each later one is a step the reach check kept within one period's slew, so it is
      // written and its readback and statuses read once, and the coils' L/R settles within the
      // period (docs/hil.md, "The update budget").
      hardware::CommandedCurrents done;
      if (s_.applied_a) {
        done = s_.lab.supply->command_currents(reach.current_a);
      } else {
        s_.lab.supply->set_currents(reach.current_a);
        done.read_a = s_.lab.supply->settled_currents();
      }
      const Clock::SteadyTime applied = clock.now();
      if (done.written) event.written_t_s = s_.t_s(*done.written);
      if (s_.ambient) s_.ambient->coils_commanded(applied, reach.current_a);
      s_.applied_a = reach.current_a;
      event.applied = true;
      event.result = "applied";
      event.applied_t_s = s_.t_s(applied);
      event.set_a = reach.current_a;
      event.read_a = done.read_a;
    } catch (const hardware::HardwareError& e) {
      if (ended) record(*ended);
      refuse_set(hil::ErrorCode::fault, fmt::format("the supply failed: {}", e.what()));
      throw;
    } catch (...) {
      if (ended) record(*ended);  // whatever failed, the held field's row is not lost
      throw;
    }
    ++s_.outcome.updates;
    recent_.push_back(received);
    if (recent_.size() > kRateWindow) recent_.pop_front();
    reply(hil::applied_reply(set.id, event.received_t_s, event.applied_t_s, set.field_ut, event.set_a, event.read_a));
    if (ended) record(*ended);
    held_ = event;
  }

 public:
  // The field applied last is no longer held (the client ended): its row is written.
  void end_hold() {
    if (const std::optional<HilSetEvent> ended = take_hold()) record(*ended);
  }

 private:
  // The field applied last is no longer held (a new one is about to be, or the client ended): its
  // row gets the last samples that came after it was applied, to be recorded by the caller.
  std::optional<HilSetEvent> take_hold() {
    if (!held_) return std::nullopt;
    HilSetEvent event = *held_;
    held_.reset();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    event.held_until_t_s = s_.t_s(s_.options.clock->now());
    const auto last_after = [&](const InstrumentFeed& feed, double& t_s, Vec3& field_ut) {
      const auto latest = feed.latest();
      if (latest && s_.sample_t_s(latest->sample) > event.applied_t_s) {
        t_s = s_.sample_t_s(latest->sample);
        field_ut = latest->sample.field_ut;
      } else {
        t_s = nan;
        field_ut = Vec3::Constant(nan);
      }
    };
    last_after(s_.reference, event.reference_t_s, event.reference_ut);
    last_after(s_.sensor, event.sensor_t_s, event.sensor_ut);
    return event;
  }

  void on(const hil::Read&) {
    bool any = false;
    for (const auto& [name, feed] : feeds()) {
      if (const auto latest = feed->latest()) {
        reply(hil::sample_reply(name, s_.sample_t_s(latest->sample), latest->sample.field_ut));
        any = true;
      }
    }
    if (!any) refuse({hil::ErrorCode::fault, "no sample yet from the sensor or the reference: read again", ""});
  }

  void on(const hil::Subscribe& sub) {
    subscribed_.clear();
    for (const std::string& name : sub.instruments) subscribed_.insert(name);
    sensor_seen_ = s_.sensor.next_number() - 1;
    reference_seen_ = s_.reference.next_number() - 1;
  }

  void on(const hil::Status&) {
    reply(hil::status_reply({.state = s_.outputs_on ? "applied" : "zero",
                             .updates = s_.outcome.updates,
                             .refused = s_.outcome.refused,
                             .timeouts = s_.outcome.timeouts,
                             .last_error = s_.last_error,
                             .budget_hz = s_.options.budget_hz,
                             .client_timeout_ms = s_.options.client_timeout_ms}));
  }

  std::vector<std::pair<const char*, InstrumentFeed*>> feeds() {
    return {{hil::kSensor, &s_.sensor}, {hil::kReference, &s_.reference}};
  }

  void push_samples() {
    if (subscribed_.empty()) return;
    const auto push = [&](const char* name, InstrumentFeed& feed, long& seen) {
      if (!subscribed_.count(name)) return;
      for (const FeedSample& f : feed.take_after(seen)) {
        reply(hil::sample_reply(name, s_.sample_t_s(f.sample), f.sample.field_ut));
        seen = f.number;
      }
    };
    push(hil::kSensor, s_.sensor, sensor_seen_);
    push(hil::kReference, s_.reference, reference_seen_);
  }

  void record(const HilSetEvent& event) {
    if (s_.options.on_set) s_.options.on_set(event);
  }

  Serving& s_;
  HilConnection& c_;
  long number_;
  bool hello_done_ = false;
  Clock::SteadyTime received_{};    // when the line being handled was read
  Clock::SteadyTime last_heard_{};  // when the last line's handling (and its reply) was done
  double period_s_;  // the client's update period, for the slew check
  std::deque<Clock::SteadyTime> recent_;
  std::optional<HilSetEvent> held_;  // the last applied set, its row waiting for the end of its hold
  std::set<std::string> subscribed_;
  long sensor_seen_ = -1;
  long reference_seen_ = -1;
};

}  // namespace

HilOutcome serve_hil(HilListener& listener, const sequencer::EngineLab& lab, const HilServeOptions& options) {
  Serving s(lab, options);
  Clock& clock = *options.clock;
  try {
    Clock::SteadyTime waiting_since = clock.now();
    while (true) {
      if (s.stop_requested()) {
        s.outcome.ended = "stopped by the operator (Ctrl-C or SIGTERM)";
        break;
      }
      if (options.max_clients && s.outcome.clients >= *options.max_clients) {
        s.outcome.ended = fmt::format("served {} client(s) (--clients)", s.outcome.clients);
        break;
      }
      if (options.wait_s && seconds_of(clock.now() - waiting_since) > *options.wait_s) {
        s.outcome.ended = fmt::format("no client within {:g} s (--wait-s)", *options.wait_s);
        break;
      }
      auto connection = listener.accept(std::chrono::milliseconds(50));
      if (!connection) continue;
      const long number = ++s.outcome.clients;
      options.log->info("hil: client {} connected from {}", number, (*connection)->peer());
      ClientSession session(s, **connection, number);
      End end = End::stopped;
      try {
        end = session.run();
      } catch (...) {
        session.end_hold();  // its row on disk before the failure goes up
        throw;
      }
      session.end_hold();
      (*connection)->close();
      switch (end) {
        case End::disconnected:
          s.zero(fmt::format("client {} disconnected", number));
          options.log->info("hil: client {} disconnected", number);
          break;
        case End::timed_out: {
          ++s.outcome.timeouts;
          s.zero(fmt::format("client {} silent for {} ms", number, options.client_timeout_ms));
          const double zero_after_s = seconds_of(clock.now() - session.last_heard());
          options.log->warn("hil: client {} silent for {} ms (hil.client_timeout_ms): closed, the coils at zero {:.3f} s "
                            "after its last message",
                            number, options.client_timeout_ms, zero_after_s);
          if (options.on_timeout) options.on_timeout(number, s.t_s(clock.now()), zero_after_s);
          break;
        }
        case End::refused_token:
          s.zero(fmt::format("client {} refused", number));
          break;
        case End::stopped:
          s.zero("stopped by the operator");
          break;
      }
      waiting_since = clock.now();
    }
  } catch (...) {
    try {
      s.zero("the hil session failed");
    } catch (const std::exception& e) {
      options.log->error("hil: could not bring the supply to a safe state: {}: switch it off by hand", e.what());
    }
    throw;
  }
  s.zero("the hil session ended");
  if (s.ambient) {
    options.log->info("hil: the monitor's samples: {} made into the ambient change, {} passed over (taken while the "
                      "coils moved, or unusable)",
                      s.ambient->used(), s.ambient->passed_over());
  }
  return s.outcome;
}

}  // namespace helmcal::live
