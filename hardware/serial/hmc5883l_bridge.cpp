#include "hardware/serial/hmc5883l_bridge.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/serial/deadline.hpp"
#include "hardware/serial/reopen_line.hpp"
#include "hardware/serial_line.hpp"

namespace helmcal::hardware {
namespace {

using Steady = std::chrono::steady_clock;
using std::chrono::milliseconds;

bool starts_with(const std::string& s, std::string_view prefix) { return s.rfind(prefix, 0) == 0; }

std::string rate_text(double hz) {
  std::ostringstream out;
  out << hz;
  return out.str();
}


// "S,<a>,<b>,<c>": three signed integers.
std::optional<std::array<std::int32_t, 3>> parse_counts(std::string_view payload) {
  if (payload.size() < 2 || payload[0] != 'S' || payload[1] != ',') return std::nullopt;
  std::array<std::int32_t, 3> v{};
  const char* p = payload.data() + 2;
  const char* end = payload.data() + payload.size();
  for (std::size_t k = 0; k < 3; ++k) {
    const auto [next, ec] = std::from_chars(p, end, v[k]);
    if (ec != std::errc() || next == p) return std::nullopt;
    p = next;
    if (k < 2) {
      if (p == end || *p != ',') return std::nullopt;
      ++p;
    }
  }
  if (p != end) return std::nullopt;
  return v;
}

}  // namespace

int hmc_gain_index(int gain_lsb_per_gauss) {
  for (std::size_t i = 0; i < kHmcGains.size(); ++i) {
    if (kHmcGains[i] == gain_lsb_per_gauss) return static_cast<int>(i);
  }
  return -1;
}

Hmc5883lBridge::Hmc5883lBridge(SensorConfig config, Clock& clock)
    : config_(std::move(config)), clock_(clock), active_gain_(config_.gain_lsb_per_gauss) {}

Hmc5883lBridge::~Hmc5883lBridge() = default;

std::string Hmc5883lBridge::describe() const { return "HMC5883L bridge on " + config_.serial.path; }

std::string Hmc5883lBridge::open() {
  if (!line_) line_ = make_serial_line(config_.serial, clock_);
  line_->open();
  configure_device();
  stats_ = {};
  consecutive_bad_ = 0;
  return identification_;
}

void Hmc5883lBridge::close() {
  if (line_ && line_->is_open()) {
    try {
      line_->write("STREAM OFF\n");
    } catch (const HardwareError&) {
      // Closing anyway: a line that already failed has nothing to stop.
    }
    line_->close();
  }
}

void Hmc5883lBridge::configure_device() {
  line_->discard_input();
  // An Arduino resets when its port opens and boots for ~2 s: ask again until open_timeout.
  const auto deadline = Steady::now() + config_.open_timeout;
  identification_.clear();
  while (identification_.empty()) {
    const milliseconds left = remaining_until(deadline);
    if (left.count() <= 0) {
      throw HardwareError(describe() + ": no identification (#ID) within " +
                          std::to_string(config_.open_timeout.count()) +
                          " ms: check the bridge is powered and runs the hmc5883l_bridge firmware, the "
                          "baud rate (" + std::to_string(config_.serial.baud) + ") and the path");
    }
    line_->write("ID?\n");
    const auto ask_until = Steady::now() + std::min(left, config_.command_timeout);
    while (Steady::now() < ask_until) {
      const auto got = line_->read_line(remaining_until(ask_until));
      if (!got) break;
      if (starts_with(*got, "#ERR I2C")) {
        throw HardwareError(fmt::format("{}: the bridge answers but its chip does not: '{}'", describe(), got->substr(5)));
      }
      if (starts_with(*got, "#ERR CHIP")) {
        // The sketch found another magnetometer (a QMC5883L on many GY-271 boards): no retry helps.
        throw HardwareError(fmt::format(
            "{}: the bridge found no HMC5883L: '{}'. helmcal drives the HMC5883L (I2C 0x1E, ident H43) only; "
            "use a board that carries one (docs/protocols.md, GY-271)",
            describe(), got->substr(5)));
      }
      if (starts_with(*got, "#ID")) {
        identification_ = got->substr(got->find_first_not_of(" ", 3) == std::string::npos ? got->size()
                                                                                          : got->find_first_not_of(" ", 3));
        break;
      }
    }
  }
  command("GAIN " + std::to_string(config_.gain_lsb_per_gauss), "#OK GAIN");
  active_gain_ = config_.gain_lsb_per_gauss;
  command("RATE " + rate_text(config_.rate_hz), "#OK RATE");
  command("AVG " + std::to_string(config_.averaging), "#OK AVG");
  command("BIAS NORMAL", "#OK BIAS");
  command("STREAM ON", "#OK STREAM");
}

std::string Hmc5883lBridge::command(const std::string& text, const std::string& expect_prefix) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    line_->write(text + "\n");
    const auto deadline = Steady::now() + config_.command_timeout;
    while (true) {
      const milliseconds left = remaining_until(deadline);
      if (left.count() <= 0) break;
      const auto got = line_->read_line(left);
      if (!got) break;
      if (starts_with(*got, expect_prefix)) return *got;
      if (starts_with(*got, "#ERR")) {
        throw HardwareError(describe() + ": the bridge refused '" + text + "': " + *got +
                            " (check the sensor section of the lab config against docs/protocols.md)");
      }
      // Samples and other notices may come before the reply: skip them.
    }
  }
  throw HardwareError(describe() + ": no reply to '" + text + "' within " +
                      std::to_string(config_.command_timeout.count()) +
                      " ms (twice): check the bridge firmware speaks docs/protocols.md and is not stalled");
}

void Hmc5883lBridge::flush() {
  if (line_ && line_->is_open()) line_->discard_input();
}

std::optional<MagSample> Hmc5883lBridge::parse_sample(const std::string& line, int gain) const {
  std::string_view payload = line;
  if (config_.checksum) {
    const auto verified = verify_checksum(line);
    if (!verified) return std::nullopt;
    payload = *verified;
  }
  const auto counts = parse_counts(payload);
  if (!counts) return std::nullopt;
  MagSample s;
  s.time = clock_.wall_now();
  for (std::size_t k = 0; k < 3; ++k) {
    const auto axis = static_cast<std::size_t>(config_.axes.order[k]);
    const std::int32_t c = (*counts)[k];
    // The chip's data registers hold -2048..2047, or -4096 on an overflow (HMC5883L datasheet
    // p.15, "Data Output X Registers A and B"): any other count is not the chip's, so the line is
    // bad. Taken as a count it could even become the overflow mark once the axis map flips its
    // sign (+4096 read as -4096: found by fuzz/bridge_line_target.cpp).
    if (c != kHmcOverflow && (c < kHmcCountMin || c > kHmcCountMax)) return std::nullopt;
    if (c == kHmcOverflow) {
      // The mark is kept as sent; the field of that axis is unknown.
      s.overflow = true;
      s.raw[axis] = kHmcOverflow;
      s.field_ut[static_cast<Eigen::Index>(axis)] = std::nan("");
      continue;
    }
    s.raw[axis] = config_.axes.sign[k] * c;
    s.field_ut[static_cast<Eigen::Index>(axis)] = s.raw[axis] * kUtPerGauss / gain;
  }
  return s;
}

void Hmc5883lBridge::reopen_after_failure(const std::string& what) {
  reopen_line(*line_, config_.reconnect_attempts, config_.reconnect_delay, [this] { configure_device(); }, describe(), what,
              "check the USB cable and that the bridge is powered");
  ++stats_.reconnects;
  consecutive_bad_ = 0;
}

MagSample Hmc5883lBridge::read(std::chrono::milliseconds timeout) { return read_sample(timeout, std::nullopt); }

MagSample Hmc5883lBridge::read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout) {
  return read_sample(timeout, t);
}

MagSample Hmc5883lBridge::read_sample(std::chrono::milliseconds timeout, std::optional<Clock::SteadyTime> not_before) {
  if (!line_) throw HardwareError(describe() + ": read before open()");
  SampleDeadline deadline(timeout, &stats_.held_up_waits);
  while (true) {
    const milliseconds left = deadline.remaining();
    if (left.count() <= 0) {
      ++stats_.timeouts;
      throw HardwareError(describe() + ": no sample within " + std::to_string(timeout.count()) +
                          " ms (stream stalled" + held_up_note(deadline) +
                          "): check the bridge is powered and streaming, the baud rate (" +
                          std::to_string(config_.serial.baud) + ") and the cable");
    }
    std::optional<SerialLine::ReceivedLine> received;
    try {
      if (!line_->is_open()) throw HardwareError(describe() + ": the line is closed");
      received = line_->read_received_line(left);
    } catch (const HardwareError& e) {
      reopen_after_failure(e.what());
      continue;
    }
    if (!received) continue;
    // Sent before the settle ended: passed over, as a flush would have dropped it.
    if (not_before && received->began_after < *not_before) continue;
    const std::string* got = &received->text;
    if (!got->empty() && got->front() == '#') {
      // Replies and notices are never samples; an unsolicited error counts as a bad line.
      if (!starts_with(*got, "#ERR")) continue;
    } else if (auto sample = parse_sample(*got, active_gain_)) {
      consecutive_bad_ = 0;
      ++stats_.samples;
      sample->arrived_after = received->began_after;
      return *sample;
    }
    ++stats_.garbage_lines;
    if (++consecutive_bad_ > config_.max_consecutive_bad_lines) {
      consecutive_bad_ = 0;
      throw HardwareError(describe() + ": " + std::to_string(config_.max_consecutive_bad_lines + 1) +
                          " bad lines in a row (last: '" + got->substr(0, 60) +
                          "'): check the baud rate, the firmware and for electrical noise on the cable");
    }
  }
}

Hmc5883lBridge::BiasReading Hmc5883lBridge::average_counts(int samples, std::chrono::milliseconds timeout) {
  line_->discard_input();
  BiasReading r;
  // The first sample may have been measured before the change: skip it.
  for (int i = -1; i < samples; ++i) {
    const MagSample s = read(timeout);
    if (s.overflow) r.saturated = true;
    if (i >= 0 && !s.overflow) r.counts += Vec3(s.raw[0], s.raw[1], s.raw[2]);
  }
  r.counts /= samples;
  return r;
}

Hmc5883lBridge::BiasReading Hmc5883lBridge::bias_reading(const char* mode, std::chrono::milliseconds timeout) {
  command(fmt::format("BIAS {}", mode), "#OK BIAS");
  return average_counts(config_.self_test_samples, timeout);
}

void Hmc5883lBridge::restore_after_self_test() {
  command("BIAS NORMAL", "#OK BIAS");
  command("GAIN " + std::to_string(config_.gain_lsb_per_gauss), "#OK GAIN");
  active_gain_ = config_.gain_lsb_per_gauss;
}

namespace {

// One axis's verdict: the magnitudes within the limits, the signs opposite, the two alike.
std::string judge_axis(double pos, double neg, double min_counts, double max_counts, bool& ok) {
  const double p = std::abs(pos);
  const double n = std::abs(neg);
  const auto within = [&](double v) { return v >= min_counts && v <= max_counts; };
  ok = false;
  if (p < min_counts / 4 && n < min_counts / 4) return "FAIL: no bias shows (a dead axis or strap)";
  if (!within(p) || !within(n)) return fmt::format("FAIL: outside {:.0f}..{:.0f}", min_counts, max_counts);
  if ((pos > 0) == (neg > 0)) return "FAIL: + and - bias read the same sign";
  if (std::abs(p - n) > kHmcSelfTestSymmetry * (p + n) / 2) {
    return fmt::format("FAIL: + and - differ by more than {:.0f} %", kHmcSelfTestSymmetry * 100);
  }
  ok = true;
  return pos > 0 ? "ok" : "ok, reversed (+ bias reads negative in the sensor frame)";
}

}  // namespace

SelfTestResult Hmc5883lBridge::self_test() {
  if (!line_ || !line_->is_open()) throw HardwareError(describe() + ": self-test before open()");
  const milliseconds sample_timeout =
      std::chrono::ceil<milliseconds>(std::chrono::duration<double>(3.0 / config_.rate_hz)) + milliseconds(500);
  SelfTestResult result;
  BiasReading positive;
  BiasReading negative;
  int gain = kHmcSelfTestGain;
  try {
    // Datasheet p.20: a saturated bias reading means the next gain (GN + 1), until 230 LSb/Ga.
    for (std::size_t gi = static_cast<std::size_t>(hmc_gain_index(kHmcSelfTestGain)); gi < kHmcGains.size(); ++gi) {
      gain = kHmcGains[gi];
      command("GAIN " + std::to_string(gain), "#OK GAIN");
      active_gain_ = gain;
      positive = bias_reading("POS", sample_timeout);
      negative = bias_reading("NEG", sample_timeout);
      if (!positive.saturated && !negative.saturated) break;
    }
  } catch (...) {
    try {
      restore_after_self_test();
    } catch (const HardwareError&) {
      // The first error is the one to report.
    }
    throw;
  }
  restore_after_self_test();
  line_->discard_input();

  result.positive_bias_counts = positive.counts;
  result.negative_bias_counts = negative.counts;
  if (positive.saturated || negative.saturated) {
    result.passed = false;
    result.detail = fmt::format(
        "bias readings saturate (-4096) at every gain down to {} LSb/Ga: the ambient field is too strong; "
        "switch the coils off or shield the sensor and run the self-test again",
        gain);
    return result;
  }
  // The limits are for gain 390 and scale with the gain (datasheet p.20).
  const double scale = static_cast<double>(gain) / kHmcSelfTestGain;
  const double min_counts = kHmcSelfTestMinCounts * scale;
  const double max_counts = kHmcSelfTestMaxCounts * scale;
  std::string detail = fmt::format(
      "bias at gain {} must read {:.0f}..{:.0f} counts per axis, + and - of opposite sign within {:.0f} % of each "
      "other;",
      gain, min_counts, max_counts, kHmcSelfTestSymmetry * 100);
  result.passed = true;
  for (int a = 0; a < 3; ++a) {
    const double pos = result.positive_bias_counts[a];
    const double neg = result.negative_bias_counts[a];
    bool ok = false;
    const std::string verdict = judge_axis(pos, neg, min_counts, max_counts, ok);
    detail += fmt::format(" {} {:+d}/{:+d} {};", kAxisNames[static_cast<std::size_t>(a)], std::lround(pos),
                          std::lround(neg), verdict);
    result.passed = result.passed && ok;
  }
  detail.pop_back();
  result.detail = detail;
  return result;
}

}  // namespace helmcal::hardware
