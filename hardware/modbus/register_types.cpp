#include "hardware/modbus/register_types.hpp"

namespace helmcal::hardware {

std::string_view to_string(RegisterTable t) {
  switch (t) {
    case RegisterTable::holding: return "holding";
    case RegisterTable::input: return "input";
    case RegisterTable::coil: return "coil";
    case RegisterTable::discrete_input: return "discrete_input";
  }
  return "?";
}

std::string_view to_string(ValueType t) {
  switch (t) {
    case ValueType::int16: return "int16";
    case ValueType::uint16: return "uint16";
    case ValueType::int32: return "int32";
    case ValueType::uint32: return "uint32";
    case ValueType::float32: return "float32";
  }
  return "?";
}

std::string_view to_string(WordOrder o) {
  return o == WordOrder::high_first ? "high_first" : "low_first";
}

std::optional<RegisterTable> parse_register_table(std::string_view text) {
  for (auto t : {RegisterTable::holding, RegisterTable::input, RegisterTable::coil, RegisterTable::discrete_input}) {
    if (text == to_string(t)) return t;
  }
  return std::nullopt;
}

std::optional<ValueType> parse_value_type(std::string_view text) {
  for (auto t : {ValueType::int16, ValueType::uint16, ValueType::int32, ValueType::uint32, ValueType::float32}) {
    if (text == to_string(t)) return t;
  }
  return std::nullopt;
}

std::optional<WordOrder> parse_word_order(std::string_view text) {
  if (text == "high_first") return WordOrder::high_first;
  if (text == "low_first") return WordOrder::low_first;
  return std::nullopt;
}

}  // namespace helmcal::hardware
