#pragma once
// The names of an option's values, written once per enum: the schema takes its allowed choices from the
// table, the case reader turns the validated string into the enum, and results and messages print the
// name. An enum opts in by specialising EnumTable with a constexpr array of {value, name} pairs.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace toughness::studies {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// Specialised for every enum read from input: `static constexpr std::array<EnumName<E>, N> values{...}`.
template <class E>
struct EnumTable;

/// The name of `e` in its table.
template <class E>
std::string name_of(E e) {
  for (const auto& v : EnumTable<E>::values)
    if (v.value == e) return std::string(v.name);
  throw std::logic_error("an enum value without a name");
}

/// The value named `name`; false when no value has that name.
template <class E>
bool parse_enum(std::string_view name, E& out) {
  for (const auto& v : EnumTable<E>::values)
    if (v.name == name) {
      out = v.value;
      return true;
    }
  return false;
}

/// The value named `name`; throws std::invalid_argument naming the allowed values otherwise (input that
/// passed the schema never does).
template <class E>
E enum_from(std::string_view name) {
  E e{};
  if (parse_enum(name, e)) return e;
  std::string allowed;
  for (const auto& v : EnumTable<E>::values) allowed += (allowed.empty() ? "" : ", ") + std::string(v.name);
  throw std::invalid_argument("\"" + std::string(name) + "\" is not one of " + allowed);
}

/// Every name, in the table's order (the schema's choices).
template <class E>
std::vector<std::string> enum_names() {
  std::vector<std::string> out;
  for (const auto& v : EnumTable<E>::values) out.emplace_back(v.name);
  return out;
}

}  // namespace toughness::studies
