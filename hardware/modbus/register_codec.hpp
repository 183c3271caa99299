#pragma once
// Numbers <-> Modbus register words, for every value type and word order of a register map.
// Pure functions: no I/O. The driver and the tests both go through here.
#include <array>
#include <cstdint>
#include <span>

#include "hardware/modbus/register_types.hpp"

namespace helmcal::hardware {

// Up to two words; `count` of them are used (register_count(type)).
struct RegisterWords {
  std::array<std::uint16_t, 2> words{0, 0};
  int count = 1;
};

// Smallest and largest count the type can hold (float32: +-3.4e38).
double min_counts(ValueType type);
double max_counts(ValueType type);

// Encodes `counts` (a value already divided by the scale). Integer types round to the nearest
// count. Throws std::range_error when the value does not fit the type or is not finite.
RegisterWords encode_counts(double counts, ValueType type, WordOrder order);
// Decodes words[0..register_count(type)) as sent by the device.
double decode_counts(std::span<const std::uint16_t> words, ValueType type, WordOrder order);

}  // namespace helmcal::hardware
