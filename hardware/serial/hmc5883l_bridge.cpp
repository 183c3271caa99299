#include "hardware/serial/hmc5883l_bridge.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <thread>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/serial/reopen_line.hpp"
#include "hardware/serial_line.hpp"

namespace helmcal::hardware {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

bool starts_with(const std::string& s, std::string_view prefix) { return s.rfind(prefix, 0) == 0; }

std::string rate_text(double hz) {
  std::ostringstream out;
  out << hz;
  return out.str();
}

milliseconds remaining_until(Clock::time_point deadline) {
  return std::chrono::ceil<milliseconds>(deadline - Clock::now());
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

Hmc5883lBridge::Hmc5883lBridge(SensorConfig config)
    : config_(std::move(config)), active_gain_(config_.gain_lsb_per_gauss) {}

Hmc5883lBridge::~Hmc5883lBridge() = default;

std::string Hmc5883lBridge::describe() const { return "HMC5883L bridge on " + config_.serial.path; }

std::string Hmc5883lBridge::open() {
  if (!line_) line_ = make_serial_line(config_.serial);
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
  const auto deadline = Clock::now() + config_.open_timeout;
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
    const auto ask_until = Clock::now() + std::min(left, config_.command_timeout);
    while (Clock::now() < ask_until) {
      const auto got = line_->read_line(remaining_until(ask_until));
      if (!got) break;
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
    const auto deadline = Clock::now() + config_.command_timeout;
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
  s.time = std::chrono::system_clock::now();
  for (std::size_t k = 0; k < 3; ++k) {
    const auto axis = static_cast<std::size_t>(config_.axes.order[k]);
    const std::int32_t c = (*counts)[k];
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

MagSample Hmc5883lBridge::read(std::chrono::milliseconds timeout) {
  if (!line_) throw HardwareError(describe() + ": read before open()");
  const auto deadline = Clock::now() + timeout;
  while (true) {
    const milliseconds left = remaining_until(deadline);
    if (left.count() <= 0) {
      ++stats_.timeouts;
      throw HardwareError(describe() + ": no sample within " + std::to_string(timeout.count()) +
                          " ms (stream stalled): check the bridge is powered and streaming, the baud rate (" +
                          std::to_string(config_.serial.baud) + ") and the cable");
    }
    std::optional<std::string> got;
    try {
      if (!line_->is_open()) throw HardwareError(describe() + ": the line is closed");
      got = line_->read_line(left);
    } catch (const HardwareError& e) {
      reopen_after_failure(e.what());
      continue;
    }
    if (!got) continue;
    if (!got->empty() && got->front() == '#') {
      // Replies and notices are never samples; an unsolicited error counts as a bad line.
      if (!starts_with(*got, "#ERR")) continue;
    } else if (auto sample = parse_sample(*got, active_gain_)) {
      consecutive_bad_ = 0;
      ++stats_.samples;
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

Vec3 Hmc5883lBridge::average_counts(int samples, std::chrono::milliseconds timeout) {
  line_->discard_input();
  Vec3 sum = Vec3::Zero();
  // The first sample may have been measured before the change: skip it.
  for (int i = -1; i < samples; ++i) {
    const MagSample s = read(timeout);
    if (s.overflow) {
      throw HardwareError(describe() + ": overflow (-4096) during self-test at gain " + std::to_string(active_gain_) +
                          ": the ambient field is too strong; switch the coils off or shield the sensor");
    }
    if (i >= 0) sum += Vec3(s.raw[0], s.raw[1], s.raw[2]);
  }
  return sum / samples;
}

SelfTestResult Hmc5883lBridge::self_test() {
  if (!line_ || !line_->is_open()) throw HardwareError(describe() + ": self-test before open()");
  const milliseconds sample_timeout =
      std::chrono::ceil<milliseconds>(std::chrono::duration<double>(3.0 / config_.rate_hz)) + milliseconds(500);
  SelfTestResult result;
  Vec3 normal;
  Vec3 positive;
  Vec3 negative;
  try {
    command("GAIN " + std::to_string(kHmcSelfTestGain), "#OK GAIN");
    active_gain_ = kHmcSelfTestGain;
    command("BIAS NORMAL", "#OK BIAS");
    normal = average_counts(config_.self_test_samples, sample_timeout);
    command("BIAS POS", "#OK BIAS");
    positive = average_counts(config_.self_test_samples, sample_timeout);
    command("BIAS NEG", "#OK BIAS");
    negative = average_counts(config_.self_test_samples, sample_timeout);
  } catch (...) {
    try {
      command("BIAS NORMAL", "#OK BIAS");
      command("GAIN " + std::to_string(config_.gain_lsb_per_gauss), "#OK GAIN");
      active_gain_ = config_.gain_lsb_per_gauss;
    } catch (const HardwareError&) {
      // The first error is the one to report.
    }
    throw;
  }
  command("BIAS NORMAL", "#OK BIAS");
  command("GAIN " + std::to_string(config_.gain_lsb_per_gauss), "#OK GAIN");
  active_gain_ = config_.gain_lsb_per_gauss;
  line_->discard_input();

  result.positive_bias_counts = positive - normal;
  result.negative_bias_counts = negative - normal;
  // The bias acts on the chip's axes; undo the configured signs to judge it there.
  std::array<int, 3> axis_sign{1, 1, 1};
  for (std::size_t k = 0; k < 3; ++k) axis_sign[static_cast<std::size_t>(config_.axes.order[k])] = config_.axes.sign[k];
  std::ostringstream detail;
  detail << "bias at gain " << kHmcSelfTestGain << " must read " << kHmcSelfTestMinCounts << ".."
         << kHmcSelfTestMaxCounts << " counts per axis;";
  result.passed = true;
  for (int a = 0; a < 3; ++a) {
    const double pos = result.positive_bias_counts[a] * axis_sign[static_cast<std::size_t>(a)];
    const double neg = -result.negative_bias_counts[a] * axis_sign[static_cast<std::size_t>(a)];
    const bool ok = pos >= kHmcSelfTestMinCounts && pos <= kHmcSelfTestMaxCounts &&
                    neg >= kHmcSelfTestMinCounts && neg <= kHmcSelfTestMaxCounts;
    detail << " " << kAxisNames[static_cast<std::size_t>(a)] << " +" << std::lround(pos) << "/-" << std::lround(neg)
           << (ok ? " ok" : " FAIL");
    result.passed = result.passed && ok;
  }
  result.detail = detail.str();
  return result;
}

}  // namespace helmcal::hardware
