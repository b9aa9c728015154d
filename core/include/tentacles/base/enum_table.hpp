// One table per enum: its values' names, in the order of the values (each value's underlying
// number is its index). The parse, the name, a field table's allowed values and a help text's
// choices all read it, so a mode is spelled once and a typo does not compile.
//
//   enum class SpeedMode { adaptive, constant };
//   template <> struct EnumNames<SpeedMode> {
//     static constexpr std::array<const char*, 2> names{"adaptive", "constant"};
//   };
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tentacles/base/error.hpp"

namespace tentacles {

template <class E>
struct EnumNames;  // specialised beside each enum

template <class E>
concept NamedEnum = requires {
  EnumNames<E>::names;
};

template <NamedEnum E>
std::string to_string(E value) {
  return EnumNames<E>::names[static_cast<std::size_t>(value)];
}

template <NamedEnum E>
std::vector<std::string> enum_choices() {
  return {EnumNames<E>::names.begin(), EnumNames<E>::names.end()};
}

// "a | b | c", for help texts.
template <NamedEnum E>
std::string enum_help() {
  std::string out;
  for (const char* n : EnumNames<E>::names) out += (out.empty() ? "" : " | ") + std::string(n);
  return out;
}

template <NamedEnum E>
std::optional<E> enum_from(const std::string& name) {
  for (std::size_t k = 0; k < EnumNames<E>::names.size(); ++k)
    if (name == EnumNames<E>::names[k]) return static_cast<E>(k);
  return std::nullopt;
}

// InputError "WHAT = 'name' is not one of a, b, c" for a name not in the table.
template <NamedEnum E>
E parse_enum(const std::string& name, const std::string& what) {
  if (const auto e = enum_from<E>(name)) return *e;
  std::string list;
  for (const char* n : EnumNames<E>::names) list += (list.empty() ? "" : ", ") + std::string(n);
  throw InputError(what + " = '" + name + "' is not one of " + list);
}

}  // namespace tentacles
