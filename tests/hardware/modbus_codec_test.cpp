// Register codec: every value type and word order, against hand-computed words, and through a
// real libmodbus server with the driver writing a setpoint and reading it back.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/modbus/register_codec.hpp"
#include "modbus_test_server.hpp"

namespace helmcal::hardware {
namespace {

struct Case {
  ValueType type;
  WordOrder order;
  double counts;
  std::uint16_t w0, w1;
};

TEST(ModbusCodec, EncodesKnownWords) {
  const Case cases[] = {
      {ValueType::int16, WordOrder::high_first, -1, 0xFFFF, 0},
      {ValueType::int16, WordOrder::high_first, 12345, 0x3039, 0},
      {ValueType::uint16, WordOrder::high_first, 65535, 0xFFFF, 0},
      {ValueType::int32, WordOrder::high_first, 100000, 0x0001, 0x86A0},
      {ValueType::int32, WordOrder::low_first, 100000, 0x86A0, 0x0001},
      {ValueType::int32, WordOrder::high_first, -2, 0xFFFF, 0xFFFE},
      {ValueType::uint32, WordOrder::high_first, 4000000000.0, 0xEE6B, 0x2800},
      {ValueType::uint32, WordOrder::low_first, 4000000000.0, 0x2800, 0xEE6B},
      {ValueType::float32, WordOrder::high_first, 1.5, 0x3FC0, 0x0000},
      {ValueType::float32, WordOrder::low_first, -2.0, 0x0000, 0xC000},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(to_string(c.type)) + " " + std::string(to_string(c.order)));
    const auto w = encode_counts(c.counts, c.type, c.order);
    ASSERT_EQ(w.count, register_count(c.type));
    EXPECT_EQ(w.words[0], c.w0);
    if (w.count == 2) {
      EXPECT_EQ(w.words[1], c.w1);
    }
    EXPECT_DOUBLE_EQ(decode_counts(std::span<const std::uint16_t>(w.words.data(), 2), c.type, c.order), c.counts);
  }
}

TEST(ModbusCodec, RoundTripsEveryTypeAndOrder) {
  for (auto type : {ValueType::int16, ValueType::uint16, ValueType::int32, ValueType::uint32, ValueType::float32}) {
    for (auto order : {WordOrder::high_first, WordOrder::low_first}) {
      for (double v : {0.0, 1.0, 7.0, 300.0, 32767.0, -5.0, -32768.0, 70000.25, -123456.0}) {
        if (v < min_counts(type) || v > max_counts(type)) continue;
        const auto w = encode_counts(v, type, order);
        const double back = decode_counts(std::span<const std::uint16_t>(w.words.data(), 2), type, order);
        const double expected = type == ValueType::float32 ? static_cast<float>(v) : std::round(v);
        EXPECT_EQ(back, expected) << to_string(type) << " " << to_string(order) << " " << v;
      }
    }
  }
}

TEST(ModbusCodec, RefusesValuesOutsideTheType) {
  EXPECT_THROW(encode_counts(32768, ValueType::int16, WordOrder::high_first), std::range_error);
  EXPECT_THROW(encode_counts(-1, ValueType::uint16, WordOrder::high_first), std::range_error);
  EXPECT_THROW(encode_counts(-1, ValueType::uint32, WordOrder::low_first), std::range_error);
  EXPECT_THROW(encode_counts(std::nan(""), ValueType::float32, WordOrder::high_first), std::range_error);
  EXPECT_THROW(decode_counts(std::span<const std::uint16_t>(), ValueType::int16, WordOrder::high_first),
               std::range_error);
}

// A bipolar map whose readback is the setpoint register itself: set_currents() passes its
// readback check only if what the server stored decodes to what was written.
SupplyConfig loopback_map(int port, ValueType type, WordOrder order, double scale) {
  SupplyConfig c;
  c.name = "codec test";
  c.link.tcp = {"127.0.0.1", port};
  c.link.response_timeout = std::chrono::milliseconds(200);
  c.limits = {2.0, 1000.0, 1e-3};
  c.ramp_step = std::chrono::milliseconds(1);
  c.settle_timeout = std::chrono::milliseconds(200);
  c.poll_interval = std::chrono::milliseconds(1);
  for (int i = 0; i < 3; ++i) {
    auto& ch = c.channels[i];
    ch.unit_id = 1;
    ch.setpoint = {{1, RegisterTable::holding, 10 + 2 * i, {}}, type, order, scale, false};
    ch.readback = ch.setpoint;
    ch.output_enable = {{1, RegisterTable::coil, 0, {}}, 1, 0};
    if (!is_signed(type)) ch.polarity = SwitchRegister{{1, RegisterTable::coil, 1 + i, {}}, 1, 0};
  }
  return c;
}

TEST(ModbusCodec, RoundTripsThroughARealServer) {
  testing::ModbusTestServer server({1});
  for (auto type : {ValueType::int16, ValueType::uint16, ValueType::int32, ValueType::uint32, ValueType::float32}) {
    for (auto order : {WordOrder::high_first, WordOrder::low_first}) {
      SCOPED_TRACE(std::string(to_string(type)) + " " + std::string(to_string(order)));
      const double scale = type == ValueType::float32 ? 1.0 : (register_count(type) == 2 ? 1e-6 : 1e-4);
      ModbusCoilSupply supply(loopback_map(server.port(), type, order, scale));
      supply.activate();
      const Vec3 target(1.2345, -0.5, 0.0625);
      supply.set_currents(target);
      const Vec3 back = supply.read_currents();
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(back(i), target(i), scale / 2 + 1e-7);
      // The words on the server are what the codec says, at the addresses of the map.
      const auto w = encode_counts(std::abs(target(0)) / scale, type, order);
      EXPECT_EQ(server.holding(1, 10), w.words[0]);
      if (w.count == 2) {
        EXPECT_EQ(server.holding(1, 11), w.words[1]);
      }
      if (!is_signed(type)) {
        EXPECT_TRUE(server.coil(1, 2)) << "y is negative: its polarity relay is reversed";
      }
      supply.deactivate();
      EXPECT_FALSE(server.coil(1, 0)) << "outputs off after deactivate";
    }
  }
}

}  // namespace
}  // namespace helmcal::hardware
