#pragma once
// The HMC5883L behind its serial bridge (hardware/firmware/hmc5883l_bridge, docs/protocols.md).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "hardware/magnetometer.hpp"
#include "hardware/serial/magnetometer_config.hpp"

namespace helmcal::hardware {

// The gain table of the chip (HMC5883L datasheet p.13, Table 9): LSB per gauss for each of its
// eight settings, and the "recommended sensor field range" of each (gauss). The range is advice,
// not a limit: at every gain the ADC reads -2048..2047, and only beyond that (or on a math
// overflow in a bias measurement) does a register read -4096 (p.15). At 1090 LSb/Ga that is
// 1.88 Ga, well past the recommended 1.3 Ga.
inline constexpr std::array<int, 8> kHmcGains{1370, 1090, 820, 660, 440, 390, 330, 230};
inline constexpr std::array<double, 8> kHmcRangeGauss{0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1};
inline constexpr std::array<double, 7> kHmcRatesHz{0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0};
inline constexpr std::int32_t kHmcOverflow = -4096;
// The ADC's output range at every gain (datasheet p.15); only kHmcOverflow lies outside it.
inline constexpr std::int32_t kHmcCountMin = -2048;
inline constexpr std::int32_t kHmcCountMax = 2047;
inline constexpr double kUtPerGauss = 100.0;
// Self-test bias fields (datasheet p.19): the straps make about 1.16 Ga on X and Y, 1.08 Ga on Z.
inline constexpr double kHmcBiasGaussXY = 1.16;
inline constexpr double kHmcBiasGaussZ = 1.08;
// The self-test starts at gain 390 (CRB 0xA0), where the bias must read 243..575 counts (datasheet
// p.4 "Self Test" limits, p.19-20); at another gain the limits scale with it. When a bias reading
// saturates (-4096) the datasheet's procedure selects the next gain (GN + 1) and repeats.
inline constexpr int kHmcSelfTestGain = 390;
inline constexpr double kHmcSelfTestMinCounts = 243;
inline constexpr double kHmcSelfTestMaxCounts = 575;
// Ours, not the datasheet's: the positive and negative bias of an axis, the same strap current
// reversed, must agree in magnitude within 10 % of their mean (a healthy chip: a few %).
inline constexpr double kHmcSelfTestSymmetry = 0.10;

// Index of a gain in kHmcGains, or -1.
int hmc_gain_index(int gain_lsb_per_gauss);

class SerialLine;

class Hmc5883lBridge final : public Magnetometer {
 public:
  // `clock` stamps the samples (MagSample::time, arrived_after); the timeouts are real time.
  explicit Hmc5883lBridge(SensorConfig config, Clock& clock = real_clock());
  ~Hmc5883lBridge() override;

  std::string describe() const override;
  // Opens the line, identifies the bridge (ID?) and applies gain, rate and averaging; the stream
  // is on when it returns. Returns the bridge's identification.
  std::string open() override;
  void close() override;
  void flush() override;
  MagSample read(std::chrono::milliseconds timeout) override;
  // Lines that began before `t` are skipped unparsed: they are not bad lines.
  MagSample read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout) override;
  StreamStats stats() const override { return stats_; }
  double rate_hz() const override { return config_.rate_hz; }

  bool supports_self_test() const override { return true; }
  // Positive and negative bias, whose readings the chip itself makes the difference of (biased
  // minus external field, datasheet p.19): nothing is subtracted here. Judged per chip axis by
  // magnitude, so any axis_order/axis_signs passes: 243..575 counts at gain 390 (scaled at the
  // next gains, taken when a bias reading saturates), opposite signs for + and -, and magnitudes
  // within kHmcSelfTestSymmetry. Reports each axis's sign. Restores the configured gain and
  // normal mode afterwards.
  SelfTestResult self_test() override;

  const SensorConfig& config() const { return config_; }

 private:
  void configure_device();
  std::string command(const std::string& text, const std::string& expect_prefix);
  void reopen_after_failure(const std::string& what);
  std::optional<MagSample> parse_sample(const std::string& line, int gain) const;
  MagSample read_sample(std::chrono::milliseconds timeout, std::optional<Clock::SteadyTime> not_before);
  struct BiasReading {
    Vec3 counts = Vec3::Zero();  // sensor frame, averaged
    bool saturated = false;      // some sample read -4096
  };
  BiasReading average_counts(int samples, std::chrono::milliseconds timeout);
  BiasReading bias_reading(const char* mode, std::chrono::milliseconds timeout);
  void restore_after_self_test();

  SensorConfig config_;
  Clock& clock_;
  std::unique_ptr<SerialLine> line_;
  StreamStats stats_;
  int active_gain_;
  int consecutive_bad_ = 0;
  std::string identification_;
};

}  // namespace helmcal::hardware
