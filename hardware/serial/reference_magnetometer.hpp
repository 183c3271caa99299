#pragma once
// The reference magnetometer at the coil centre (the paper's VEMA, or any fluxgate whose lines
// the `reference:` config can describe). Protocol: docs/protocols.md.
#include <memory>
#include <optional>
#include <regex>

#include "hardware/magnetometer.hpp"
#include "hardware/serial/magnetometer_config.hpp"

namespace helmcal::hardware {

class SerialLine;

class ReferenceMagnetometer final : public Magnetometer {
 public:
  // `clock` stamps the samples (MagSample::time, arrived_after); the timeouts are real time.
  explicit ReferenceMagnetometer(ReferenceConfig config, Clock& clock = real_clock());
  ~ReferenceMagnetometer() override;

  std::string describe() const override;
  std::string open() override;
  void close() override;
  void flush() override;
  // raw holds the values rounded in the device's unit (nT by default), in sensor axis order.
  MagSample read(std::chrono::milliseconds timeout) override;
  // Lines that began before `t` are skipped unparsed: they are not bad lines.
  MagSample read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout) override;
  StreamStats stats() const override { return stats_; }
  double rate_hz() const override { return config_.rate_hz; }

  const ReferenceConfig& config() const { return config_; }

 private:
  void start_device();
  void reopen_after_failure(const std::string& what);
  MagSample read_sample(std::chrono::milliseconds timeout, std::optional<Clock::SteadyTime> not_before);

  ReferenceConfig config_;
  Clock& clock_;
  std::regex regex_;
  std::unique_ptr<SerialLine> line_;
  StreamStats stats_;
  int consecutive_bad_ = 0;
};

// Parses one line by the config's format; nullopt when it is not a sample. Exposed for tests.
std::optional<Vec3> parse_reference_line(const ReferenceConfig& config, const std::regex& regex,
                                         const std::string& line);

}  // namespace helmcal::hardware
