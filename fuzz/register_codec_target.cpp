// Fuzz target: the register-map decoding of the Modbus coil supply (hardware/modbus/
// register_codec.hpp). Words from the wire decode for every type and word order without UB; a
// decoded value that fits re-encodes to the same words; encoding refuses what does not fit with
// std::range_error, never with a wrapped or undefined value.
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "hardware/modbus/register_codec.hpp"

namespace helmcal::fuzz::register_codec {

using hardware::ValueType;
using hardware::WordOrder;

constexpr ValueType kTypes[] = {ValueType::int16, ValueType::uint16, ValueType::int32, ValueType::uint32,
                                ValueType::float32};
constexpr WordOrder kOrders[] = {WordOrder::high_first, WordOrder::low_first};

void check_decode(const std::uint16_t words[2], ValueType type, WordOrder order) {
  const double counts = hardware::decode_counts(std::span<const std::uint16_t>(words, 2), type, order);
  if (!std::isfinite(counts)) return;  // float32 NaN / inf from the wire: the driver checks it
  if (counts < hardware::min_counts(type) || counts > hardware::max_counts(type))
    unexpected("register_codec", "decoded value outside the type's range");
  const hardware::RegisterWords back = hardware::encode_counts(counts, type, order);
  for (int k = 0; k < back.count; ++k) {
    if (back.words[static_cast<std::size_t>(k)] != words[k] && type != ValueType::float32)
      unexpected("register_codec", "decode then encode changed the words");
  }
}

void check_encode(double counts, ValueType type, WordOrder order) {
  try {
    const hardware::RegisterWords w = hardware::encode_counts(counts, type, order);
    const double back = hardware::decode_counts(std::span<const std::uint16_t>(w.words.data(), 2), type, order);
    // Integers round to the nearest count; float32 keeps about 7 digits.
    const double tolerance = type == ValueType::float32 ? std::abs(counts) * 1e-6 + 1e-30 : 0.5 + 1e-9;
    if (!(std::abs(back - counts) <= tolerance)) unexpected("register_codec", "encode then decode lost the value");
  } catch (const std::range_error&) {
    // documented refusal: does not fit the type, or not finite
  }
}

}  // namespace helmcal::fuzz::register_codec

HELMCAL_FUZZ_TARGET(register_codec) {
  using namespace helmcal::fuzz::register_codec;
  for (std::size_t at = 0; at + 4 <= size; at += 4) {
    std::uint16_t words[2];
    words[0] = static_cast<std::uint16_t>(data[at] << 8 | data[at + 1]);
    words[1] = static_cast<std::uint16_t>(data[at + 2] << 8 | data[at + 3]);
    float f;
    std::memcpy(&f, data + at, sizeof f);
    for (ValueType type : kTypes) {
      for (WordOrder order : kOrders) {
        check_decode(words, type, order);
        check_encode(static_cast<double>(f), type, order);
        check_encode(static_cast<double>(static_cast<std::int32_t>(static_cast<std::uint32_t>(words[0]) << 16 | words[1])) / 3.0, type, order);
      }
    }
  }
  return 0;
}
