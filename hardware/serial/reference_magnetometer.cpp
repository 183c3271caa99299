#include "hardware/serial/reference_magnetometer.hpp"

#include <charconv>
#include <cmath>
#include <thread>
#include <vector>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/serial/deadline.hpp"
#include "hardware/serial/reopen_line.hpp"
#include "hardware/serial_line.hpp"

namespace helmcal::hardware {
namespace {

using Steady = std::chrono::steady_clock;
using std::chrono::milliseconds;


std::optional<double> parse_number(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string_view> split(std::string_view line, const std::string& separator) {
  std::vector<std::string_view> out;
  if (separator == " ") {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      out.push_back(line.substr(start, i - start));
    }
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t at = line.find(separator, start);
    out.push_back(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + separator.size();
  }
  return out;
}

}  // namespace

std::optional<Vec3> parse_reference_line(const ReferenceConfig& config, const std::regex& regex,
                                         const std::string& line) {
  std::string_view payload = line;
  if (config.checksum) {
    const auto verified = verify_checksum(line);
    if (!verified) return std::nullopt;
    payload = *verified;
  }
  std::array<double, 3> values{};
  if (config.format == "regex") {
    std::match_results<std::string_view::const_iterator> m;
    if (!std::regex_match(payload.begin(), payload.end(), m, regex) || m.size() != 4) return std::nullopt;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto v = parse_number(std::string_view(&*m[k + 1].first, static_cast<std::size_t>(m[k + 1].length())));
      if (m[k + 1].length() == 0 || !v) return std::nullopt;
      values[k] = *v;
    }
  } else {
    const auto fields = split(payload, config.separator);
    if (config.field_count > 0 && static_cast<int>(fields.size()) != config.field_count) return std::nullopt;
    if (!config.tag.empty() && (fields.empty() || fields[0] != config.tag)) return std::nullopt;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto index = static_cast<std::size_t>(config.fields[k]);
      if (index >= fields.size()) return std::nullopt;
      const auto v = parse_number(fields[index]);
      if (!v) return std::nullopt;
      values[k] = *v;
    }
  }
  Vec3 out;
  for (std::size_t k = 0; k < 3; ++k) out[config.axes.order[k]] = config.axes.sign[k] * values[k];
  return out;
}

ReferenceMagnetometer::ReferenceMagnetometer(ReferenceConfig config, Clock& clock)
    : config_(std::move(config)), clock_(clock) {
  if (config_.format == "regex") regex_ = std::regex(config_.regex);
}

ReferenceMagnetometer::~ReferenceMagnetometer() = default;

std::string ReferenceMagnetometer::describe() const { return config_.role + " on " + config_.serial.path; }

std::string ReferenceMagnetometer::open() {
  if (!line_) line_ = make_serial_line(config_.serial, clock_);
  line_->open();
  start_device();
  std::string id = "no identification (identify_command is empty)";
  if (!config_.identify_command.empty()) {
    const auto deadline = Steady::now() + config_.open_timeout;
    id.clear();
    while (id.empty()) {
      const milliseconds left = remaining_until(deadline);
      if (left.count() <= 0) {
        throw HardwareError(describe() + ": no identification ('" + config_.identify_reply + "...') to '" +
                            config_.identify_command + "' within " + std::to_string(config_.open_timeout.count()) +
                            " ms: check the instrument is on, the baud rate (" + std::to_string(config_.serial.baud) +
                            ") and " + config_.section + ".identify_command (empty if it has none)");
      }
      line_->write(config_.identify_command + "\n");
      const auto ask_until = Steady::now() + std::min(left, milliseconds(300));
      while (Steady::now() < ask_until) {
        const auto got = line_->read_line(remaining_until(ask_until));
        if (!got) break;
        if (got->rfind(config_.identify_reply, 0) == 0) {
          id = got->substr(config_.identify_reply.size());
          const auto first = id.find_first_not_of(' ');
          id = first == std::string::npos ? std::string("(empty identification)") : id.substr(first);
          break;
        }
      }
    }
  } else {
    read(config_.open_timeout);  // proves the line carries samples
  }
  stats_ = {};
  consecutive_bad_ = 0;
  return id;
}

void ReferenceMagnetometer::start_device() {
  line_->discard_input();
  for (const std::string& c : config_.init_commands) line_->write(c + "\n");
}

void ReferenceMagnetometer::close() {
  if (line_ && line_->is_open()) line_->close();
}

void ReferenceMagnetometer::flush() {
  if (line_ && line_->is_open()) line_->discard_input();
}

void ReferenceMagnetometer::reopen_after_failure(const std::string& what) {
  reopen_line(*line_, config_.reconnect_attempts, config_.reconnect_delay, [this] { start_device(); }, describe(), what,
              "check the cable and that the " + config_.role + " is powered");
  ++stats_.reconnects;
  consecutive_bad_ = 0;
}

MagSample ReferenceMagnetometer::read(std::chrono::milliseconds timeout) { return read_sample(timeout, std::nullopt); }

MagSample ReferenceMagnetometer::read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout) {
  return read_sample(timeout, t);
}

MagSample ReferenceMagnetometer::read_sample(std::chrono::milliseconds timeout,
                                             std::optional<Clock::SteadyTime> not_before) {
  if (!line_) throw HardwareError(describe() + ": read before open()");
  SampleDeadline deadline(timeout, &stats_.held_up_waits);
  const bool polled = !config_.query.empty();
  auto next_query = Steady::now();
  while (true) {
    const auto now = Steady::now();
    milliseconds left = deadline.remaining();
    if (left.count() <= 0) {
      ++stats_.timeouts;
      throw HardwareError(describe() + ": no sample within " + std::to_string(timeout.count()) +
                          " ms (stream stalled" + held_up_note(deadline) +
                          "): check the instrument is on and streaming" +
                          (polled ? " and answers '" + config_.query + "'" : std::string()) +
                          ", the baud rate and the cable");
    }
    std::optional<SerialLine::ReceivedLine> received;
    try {
      if (!line_->is_open()) throw HardwareError(describe() + ": the line is closed");
      if (polled) {
        if (now >= next_query) {
          line_->write(config_.query + "\n");
          next_query = now + config_.query_period;
        }
        left = std::min(left, std::max(milliseconds(1), remaining_until(next_query)));
      }
      received = line_->read_received_line(left);
    } catch (const HardwareError& e) {
      reopen_after_failure(e.what());
      next_query = Steady::now();
      continue;
    }
    if (!received) continue;
    // Sent before the settle ended: passed over, as a flush would have dropped it.
    if (not_before && received->began_after < *not_before) continue;
    const std::string* got = &received->text;
    if (!config_.reply_prefix.empty() && got->rfind(config_.reply_prefix, 0) == 0) {
      if (got->rfind(config_.reply_prefix + "ERR", 0) != 0) continue;  // replies are never samples
    } else if (const auto values = parse_reference_line(config_, regex_, *got)) {
      MagSample s;
      s.time = clock_.wall_now();
      s.arrived_after = received->began_after;
      s.field_ut = *values * to_ut(config_.unit);
      for (int a = 0; a < 3; ++a) s.raw[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(std::lround((*values)[a]));
      if (s.field_ut.norm() <= config_.max_field_ut) {
        consecutive_bad_ = 0;
        ++stats_.samples;
        return s;
      }
    }
    ++stats_.garbage_lines;
    if (++consecutive_bad_ > config_.max_consecutive_bad_lines) {
      consecutive_bad_ = 0;
      throw HardwareError(describe() + ": " + std::to_string(config_.max_consecutive_bad_lines + 1) +
                          " bad lines in a row (last: '" + got->substr(0, 60) +
                          "'): check the baud rate and that " + config_.section + ".format matches what the instrument sends");
    }
  }
}

}  // namespace helmcal::hardware
