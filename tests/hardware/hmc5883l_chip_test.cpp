// The HMC5883L register model against the datasheet's own examples and register descriptions
// (page numbers as in hardware/sim/hmc5883l_chip.hpp).
#include <array>
#include <cstdint>

#include <gtest/gtest.h>

#include "hardware/sim/hmc5883l_chip.hpp"

namespace {

using helmcal::sim::Hmc5883lChip;
using helmcal::sim::Hmc5883lChipConfig;
using namespace helmcal::sim;

struct Chip : ::testing::Test {
  std::array<double, 3> field_gauss{0.20, -0.015, 0.435};  // about the Earth's field
  int field_calls = 0;
  Hmc5883lChipConfig config;
  std::unique_ptr<Hmc5883lChip> chip;

  void make() {
    chip = std::make_unique<Hmc5883lChip>(config, [this](double) {
      ++field_calls;
      return field_gauss;
    });
  }
  void write(std::uint8_t reg, std::uint8_t value) {
    chip->i2c_start();
    chip->i2c_write(reg);
    chip->i2c_write(value);
    chip->i2c_stop();
  }
  std::uint8_t read(std::uint8_t reg) {
    chip->i2c_start();
    chip->i2c_write(reg);
    chip->i2c_start();
    const std::uint8_t v = chip->i2c_read();
    chip->i2c_stop();
    return v;
  }
  // The six data bytes from register 3, as X, Z, Y.
  std::array<int, 3> read_xzy() {
    chip->i2c_start();
    chip->i2c_write(kRegDataXMsb);
    chip->i2c_start();
    std::array<int, 3> out{};
    for (int& v : out) {
      const std::uint8_t msb = chip->i2c_read();
      const std::uint8_t lsb = chip->i2c_read();
      v = static_cast<std::int16_t>(static_cast<std::uint16_t>((msb << 8) | lsb));
    }
    chip->i2c_stop();
    return out;
  }
};

TEST_F(Chip, PowerOnRegistersAndIdentification) {
  make();
  EXPECT_EQ(read(kRegConfigA), 0x10);
  EXPECT_EQ(read(kRegConfigB), 0x20);
  EXPECT_EQ(read(kRegIdentA), 'H');
  // The pointer runs on from 10 to 12 and then wraps to 0 (p.11).
  chip->i2c_start();
  chip->i2c_write(kRegIdentA);
  chip->i2c_start();
  EXPECT_EQ(chip->i2c_read(), 'H');
  EXPECT_EQ(chip->i2c_read(), '4');
  EXPECT_EQ(chip->i2c_read(), '3');
  EXPECT_EQ(chip->i2c_read(), 0x10);  // CRA again
  EXPECT_EQ(chip->gain_lsb_per_gauss(), 1090);
  EXPECT_DOUBLE_EQ(chip->output_rate_hz(), 15.0);
}

TEST_F(Chip, ContinuousModeMeasuresAtTheRateInXZYOrder) {
  make();
  write(kRegConfigA, 0x14);  // 30 Hz (DO 101), 1 sample, normal
  write(kRegMode, 0x00);
  EXPECT_EQ(read(kRegStatus) & kStatusReady, 0);
  chip->advance_to(0.0065);  // 6 ms, and RDY back 250 us after the write
  EXPECT_EQ(read(kRegStatus) & kStatusReady, kStatusReady);
  const auto xzy = read_xzy();
  EXPECT_EQ(xzy[0], 218);   // 0.2 Ga * 1090
  EXPECT_EQ(xzy[1], 474);   // Z second
  EXPECT_EQ(xzy[2], -16);   // Y last
  field_calls = 0;
  chip->advance_to(0.0065 + 1.0);
  EXPECT_EQ(field_calls, 30);  // one second at 30 Hz
}

TEST_F(Chip, SingleModeMeasuresOnceThenIdles) {
  make();
  chip->advance_to(1.0);  // the power-on single measurement
  field_calls = 0;
  write(kRegMode, 0x01);
  chip->advance_to(2.0);
  EXPECT_EQ(field_calls, 1);
  EXPECT_EQ(chip->peek(kRegMode) & 0x03, 0x03);
}

TEST_F(Chip, AGainChangeAppliesFromTheSecondMeasurement) {
  make();
  write(kRegConfigB, 0xA0);  // 390 LSb/Ga
  chip->measure_now(0);
  EXPECT_EQ(read_xzy()[0], 218);  // still 1090 (p.13)
  chip->measure_now(0);
  EXPECT_EQ(read_xzy()[0], 78);   // 0.2 * 390
}

TEST_F(Chip, BiasModeHoldsTheDifferenceNotTheSum) {
  make();
  write(kRegConfigB, 0xA0);
  chip->measure_now(0);
  write(kRegConfigA, 0x71);  // the datasheet's example: 8-average, 15 Hz, positive bias (p.19)
  chip->measure_now(0);
  // Each acquisition is rounded to counts before the subtraction: the difference is within 1.
  auto xzy = read_xzy();
  EXPECT_NEAR(xzy[0], 452, 1);  // 1.16 Ga * 390, the external 0.2 Ga removed by the chip
  EXPECT_NEAR(xzy[1], 421, 1);  // 1.08 Ga * 390
  EXPECT_NEAR(xzy[2], 452, 1);
  write(kRegConfigA, 0x72);  // negative bias
  chip->measure_now(0);
  xzy = read_xzy();
  EXPECT_NEAR(xzy[0], -452, 1);
  EXPECT_NEAR(xzy[1], -421, 1);
}

TEST_F(Chip, OverflowIsBeyondTheAdcNotBeyondTheRecommendedRange) {
  make();
  write(kRegConfigB, 0x20);  // 1090: recommended 1.3 Ga, ADC 2047 counts = 1.878 Ga
  field_gauss = {1.8, -1.87, 1.9};
  chip->measure_now(0);
  chip->measure_now(0);
  const auto xzy = read_xzy();
  EXPECT_EQ(xzy[0], 1962);
  EXPECT_EQ(xzy[2], -2038);
  EXPECT_EQ(xzy[1], kHmcOverflowCode);  // 2071 counts
}

TEST_F(Chip, ASaturatedAcquisitionInBiasModeIsOverflow) {
  make();
  write(kRegConfigB, 0xA0);
  field_gauss = {4.5, 0.0, 0.0};  // 4.5 Ga reads 1755; with the strap 5.66 Ga would be 2207
  chip->measure_now(0);
  write(kRegConfigA, 0x11);
  chip->measure_now(0);
  const auto xzy = read_xzy();
  EXPECT_EQ(xzy[0], kHmcOverflowCode);
  EXPECT_NEAR(xzy[2], 452, 1);
}

TEST_F(Chip, APartialReadLocksTheDataUntilAllSixAreRead) {
  make();
  chip->measure_now(0);
  chip->measure_now(0);
  (void)read(kRegDataXMsb);  // one of six
  EXPECT_EQ(read(kRegStatus) & kStatusLock, kStatusLock);
  field_gauss = {0.5, 0.5, 0.5};
  chip->measure_now(0);  // held back
  chip->i2c_start();
  chip->i2c_write(kRegDataXMsb + 1);
  chip->i2c_start();
  for (int i = 0; i < 5; ++i) chip->i2c_read();
  chip->i2c_stop();
  EXPECT_EQ(read(kRegStatus) & kStatusLock, 0);
  EXPECT_EQ(read_xzy()[0], 218);  // the old data, not 545
  chip->measure_now(0);
  EXPECT_EQ(read_xzy()[0], 545);
}

TEST_F(Chip, ACloneNeverSetsTheReadyBit) {
  config.sets_ready_bit = false;
  make();
  write(kRegMode, 0x00);
  chip->advance_to(1.0);
  EXPECT_EQ(read(kRegStatus) & kStatusReady, 0);
  EXPECT_EQ(read_xzy()[0], 218);  // the data is there all the same
}

}  // namespace
