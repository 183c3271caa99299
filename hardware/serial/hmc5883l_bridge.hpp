#pragma once
// The HMC5883L behind its serial bridge (hardware/firmware/hmc5883l_bridge, docs/protocols.md).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "hardware/magnetometer.hpp"
#include "hardware/serial/magnetometer_config.hpp"

namespace helmcal::hardware {

// The gain table of the chip: LSB per gauss for each of its eight settings, and the field range
// of each (gauss) beyond which its ADC saturates and a register reads -4096.
inline constexpr std::array<int, 8> kHmcGains{1370, 1090, 820, 660, 440, 390, 330, 230};
inline constexpr std::array<double, 8> kHmcRangeGauss{0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1};
inline constexpr std::array<double, 7> kHmcRatesHz{0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0};
inline constexpr std::int32_t kHmcOverflow = -4096;
inline constexpr double kUtPerGauss = 100.0;
// Self-test bias fields (datasheet): the chip adds them in positive and negative bias mode.
inline constexpr double kHmcBiasGaussXY = 1.16;
inline constexpr double kHmcBiasGaussZ = 1.08;
// The self-test runs at gain 390 (datasheet), where the bias must read 243..575 counts.
inline constexpr int kHmcSelfTestGain = 390;
inline constexpr double kHmcSelfTestMinCounts = 243;
inline constexpr double kHmcSelfTestMaxCounts = 575;

// Index of a gain in kHmcGains, or -1.
int hmc_gain_index(int gain_lsb_per_gauss);

class SerialLine;

class Hmc5883lBridge final : public Magnetometer {
 public:
  explicit Hmc5883lBridge(SensorConfig config);
  ~Hmc5883lBridge() override;

  std::string describe() const override;
  // Opens the line, identifies the bridge (ID?) and applies gain, rate and averaging; the stream
  // is on when it returns. Returns the bridge's identification.
  std::string open() override;
  void close() override;
  void flush() override;
  MagSample read(std::chrono::milliseconds timeout) override;
  StreamStats stats() const override { return stats_; }
  double rate_hz() const override { return config_.rate_hz; }

  bool supports_self_test() const override { return true; }
  // Positive and negative bias at gain 390, each minus a normal reading (so the ambient field
  // cancels); passes when every axis reads 243..575 counts with the right sign. Restores the
  // configured gain and normal mode afterwards.
  SelfTestResult self_test() override;

  const SensorConfig& config() const { return config_; }

 private:
  void configure_device();
  std::string command(const std::string& text, const std::string& expect_prefix);
  void reopen_after_failure(const std::string& what);
  std::optional<MagSample> parse_sample(const std::string& line, int gain) const;
  Vec3 average_counts(int samples, std::chrono::milliseconds timeout);

  SensorConfig config_;
  std::unique_ptr<SerialLine> line_;
  StreamStats stats_;
  int active_gain_;
  int consecutive_bad_ = 0;
  std::string identification_;
};

}  // namespace helmcal::hardware
