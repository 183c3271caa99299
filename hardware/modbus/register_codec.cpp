#include "hardware/modbus/register_codec.hpp"

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace helmcal::hardware {

double min_counts(ValueType type) {
  switch (type) {
    case ValueType::int16: return std::numeric_limits<std::int16_t>::min();
    case ValueType::uint16: return 0;
    case ValueType::int32: return std::numeric_limits<std::int32_t>::min();
    case ValueType::uint32: return 0;
    case ValueType::float32: return -std::numeric_limits<float>::max();
  }
  return 0;
}

double max_counts(ValueType type) {
  switch (type) {
    case ValueType::int16: return std::numeric_limits<std::int16_t>::max();
    case ValueType::uint16: return std::numeric_limits<std::uint16_t>::max();
    case ValueType::int32: return std::numeric_limits<std::int32_t>::max();
    case ValueType::uint32: return std::numeric_limits<std::uint32_t>::max();
    case ValueType::float32: return std::numeric_limits<float>::max();
  }
  return 0;
}

namespace {

RegisterWords split32(std::uint32_t v, WordOrder order) {
  const auto high = static_cast<std::uint16_t>(v >> 16);
  const auto low = static_cast<std::uint16_t>(v & 0xFFFFu);
  RegisterWords out;
  out.count = 2;
  out.words = order == WordOrder::high_first ? std::array<std::uint16_t, 2>{high, low}
                                             : std::array<std::uint16_t, 2>{low, high};
  return out;
}

std::uint32_t join32(std::span<const std::uint16_t> w, WordOrder order) {
  const std::uint32_t first = w[0];
  const std::uint32_t second = w[1];
  return order == WordOrder::high_first ? (first << 16) | second : (second << 16) | first;
}

}  // namespace

RegisterWords encode_counts(double counts, ValueType type, WordOrder order) {
  if (!std::isfinite(counts)) throw std::range_error("value is not a finite number");
  const double value = type == ValueType::float32 ? counts : std::round(counts);
  if (value < min_counts(type) || value > max_counts(type)) {
    throw std::range_error(std::to_string(counts) + " counts do not fit " + std::string(to_string(type)));
  }
  switch (type) {
    case ValueType::int16:
      return {{static_cast<std::uint16_t>(static_cast<std::int16_t>(value)), 0}, 1};
    case ValueType::uint16:
      return {{static_cast<std::uint16_t>(value), 0}, 1};
    case ValueType::int32:
      return split32(static_cast<std::uint32_t>(static_cast<std::int32_t>(value)), order);
    case ValueType::uint32:
      return split32(static_cast<std::uint32_t>(value), order);
    case ValueType::float32:
      return split32(std::bit_cast<std::uint32_t>(static_cast<float>(value)), order);
  }
  throw std::range_error("unknown value type");
}

double decode_counts(std::span<const std::uint16_t> words, ValueType type, WordOrder order) {
  if (words.size() < static_cast<std::size_t>(register_count(type))) {
    throw std::range_error(std::string(to_string(type)) + " needs " + std::to_string(register_count(type)) +
                           " registers");
  }
  switch (type) {
    case ValueType::int16: return static_cast<std::int16_t>(words[0]);
    case ValueType::uint16: return words[0];
    case ValueType::int32: return static_cast<std::int32_t>(join32(words, order));
    case ValueType::uint32: return join32(words, order);
    case ValueType::float32: return std::bit_cast<float>(join32(words, order));
  }
  return 0;
}

}  // namespace helmcal::hardware
