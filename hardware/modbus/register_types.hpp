#pragma once
// The vocabulary of a Modbus register map: which table a register lives in, how a number is laid
// out in 16-bit words. Shared by the driver, its config parser and the codec.
#include <optional>
#include <string_view>

namespace helmcal::hardware {

// The four Modbus data tables. Only holding registers and coils can be written.
enum class RegisterTable { holding, input, coil, discrete_input };

// How a setpoint or readback value is stored. 32-bit types take two consecutive registers.
enum class ValueType { int16, uint16, int32, uint32, float32 };

// Order of the two words of a 32-bit value. Bytes within a word are always big-endian (Modbus).
// high_first = "ABCD" (the Modbus convention), low_first = "CDAB" (common on PLCs and drives).
enum class WordOrder { high_first, low_first };

std::string_view to_string(RegisterTable t);   // "holding", "input", "coil", "discrete_input"
std::string_view to_string(ValueType t);       // "int16", ...
std::string_view to_string(WordOrder o);       // "high_first", "low_first"
std::optional<RegisterTable> parse_register_table(std::string_view text);
std::optional<ValueType> parse_value_type(std::string_view text);
std::optional<WordOrder> parse_word_order(std::string_view text);

inline constexpr int register_count(ValueType t) {
  return (t == ValueType::int16 || t == ValueType::uint16) ? 1 : 2;
}
inline constexpr bool is_signed(ValueType t) {
  return t == ValueType::int16 || t == ValueType::int32 || t == ValueType::float32;
}
inline constexpr bool is_bit_table(RegisterTable t) {
  return t == RegisterTable::coil || t == RegisterTable::discrete_input;
}
inline constexpr bool is_writable(RegisterTable t) {
  return t == RegisterTable::holding || t == RegisterTable::coil;
}

}  // namespace helmcal::hardware
