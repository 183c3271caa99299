#pragma once
// The table of step names and parsers, made at compile time from StepBody's alternatives, so the
// list of steps exists once (the variant) and every step has a name and a parser by construction.
// Internal to the procedure loader.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "common/yaml_reader.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::sequencer {

struct StepInput {
  std::string file;
  YAML::Node params;  // the step's mapping (null for a bare name such as `- check`)
  YAML::Node where;   // the step's name in the file, for messages about the step as a whole
  std::string_view kind;

  // The step's keys, refusing any not in `allowed`.
  yaml::Section fields(std::initializer_list<std::string_view> allowed) const {
    return yaml::Section(file, params, std::string(kind), allowed);
  }
};

struct StepKind {
  std::string_view name;
  StepBody (*parse)(const StepInput&);
};

namespace detail {
template <class T>
StepBody parse_as(const StepInput& in) {
  return T::parse(in);
}
template <std::size_t... I>
constexpr std::array<StepKind, sizeof...(I)> make_step_table(std::index_sequence<I...>) {
  return {StepKind{std::variant_alternative_t<I, StepBody>::kName, &parse_as<std::variant_alternative_t<I, StepBody>>}...};
}
constexpr bool names_are_unique_and_set(const auto& table) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].name.empty()) return false;
    for (std::size_t j = 0; j < i; ++j) {
      if (table[i].name == table[j].name) return false;
    }
  }
  return true;
}
}  // namespace detail

// In StepBody's order: kStepTable[body.index()] is the entry of that step.
inline constexpr auto kStepTable = detail::make_step_table(std::make_index_sequence<std::variant_size_v<StepBody>>{});
static_assert(kStepTable.size() == std::variant_size_v<StepBody>, "every step type needs an entry");
static_assert(detail::names_are_unique_and_set(kStepTable), "two steps share a name, or one has none");

// "check, earth_field, prompt, ...", for messages.
inline std::string step_names() {
  std::string out;
  for (const StepKind& k : kStepTable) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

}  // namespace helmcal::sequencer
