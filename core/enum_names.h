// Names of the enums users spell (CLI options, the stats JSON's settings, the --pixel
// trace, messages). Each such enum lists its names once, beside its declaration, as a
// table returned by `enum_names(Enum)`; the functions here read that table (found by
// argument-dependent lookup), so a name is written in one place only.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ct {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
  const char* help;  // what the value does, for --help ("" when the name says it)
};

// The name of `value` ("?" for a value its table lacks).
template <class Enum>
const char* name_of(Enum value) {
  for (const EnumName<Enum>& e : enum_names(Enum{}))
    if (e.value == value) return e.name;
  return "?";
}

// The value called `name`, if any.
template <class Enum>
std::optional<Enum> value_named(std::string_view name) {
  for (const EnumName<Enum>& e : enum_names(Enum{}))
    if (name == e.name) return e.value;
  return std::nullopt;
}

// Every name, in the table's order.
template <class Enum>
std::vector<std::string> names_of() {
  std::vector<std::string> names;
  for (const EnumName<Enum>& e : enum_names(Enum{})) names.emplace_back(e.name);
  return names;
}

// "a (what a does), b or c (what c does)": the choices as --help lists them.
template <class Enum>
std::string choices_text() {
  const std::span<const EnumName<Enum>> table = enum_names(Enum{});
  std::string text;
  for (size_t i = 0; i < table.size(); ++i) {
    if (i > 0) text += i + 1 == table.size() ? " or " : ", ";
    text += table[i].name;
    if (*table[i].help) text += std::string(" (") + table[i].help + ")";
  }
  return text;
}

}  // namespace ct
