// Command-line flags from a parameter struct's field table: --name (with '-' for '_') per
// field, its help and unit, and the default shown. The flag names come from the table, so the
// command line, the scenario files and the results spell a field the same way.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <type_traits>

#include "tentacles/base/field_table.hpp"

namespace tentacles::cli {

inline std::string flag_name(const char* field) {
  std::string f = std::string("--") + field;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

// Adds one flag per field of `table`, bound to `target`; returns them by field name.
template <class T>
std::map<std::string, CLI::Option*> add_field_flags(CLI::App& cmd, const FieldTable<T>& table,
                                                    T& target) {
  std::map<std::string, CLI::Option*> out;
  for (const Field<T>& f : table.fields) {
    std::string help = f.help;
    if (*f.unit) help += std::string(help.empty() ? "" : " ") + "[" + f.unit + "]";
    std::visit(
        [&](auto v) {
          using V = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<V, EnumRef>) {  // its choices from its table
            std::string choices;
            for (const std::string& c : f.rule.choices)
              choices += (choices.empty() ? "" : " | ") + c;
            out[f.name] = cmd.add_option_function<std::string>(
                                 flag_name(f.name), [v](const std::string& n) { v.set(n); },
                                 (help.empty() ? "" : help + ": ") + choices)
                              ->check(CLI::Validator(
                                  [section = table.section, name = f.name,
                                   rule = f.rule](std::string& n) -> std::string {
                                    const std::string wrong = violation(rule, n);
                                    return wrong.empty() ? ""
                                                         : std::string(section) + " " + name +
                                                               " = '" + n + "' " + wrong;
                                  },
                                  ""))
                              ->default_str(v.get());
          } else if constexpr (std::is_same_v<V, bool>) {
            out[f.name] = cmd.add_flag(flag_name(f.name), *v, help);
          } else {
            out[f.name] = cmd.add_option(flag_name(f.name), *v, help)->capture_default_str();
          }
        },
        f.in(target));
  }
  return out;
}

// Copies into `to` the fields of `from` whose flags the command line did not give (a params
// file gives the values, a flag on the command line still wins).
template <class T>
void take_unflagged(const FieldTable<T>& table, const std::map<std::string, CLI::Option*>& flags,
                    const T& from, T& to) {
  for (const Field<T>& f : table.fields) {
    if (flags.count(f.name) && flags.at(f.name)->count() > 0) continue;
    std::visit(
        [](auto a, auto b) {
          if constexpr (std::is_same_v<decltype(a), EnumRef> &&
                        std::is_same_v<decltype(b), EnumRef>)
            b.set(a.get());
          else if constexpr (std::is_same_v<decltype(a), decltype(b)>)
            *b = *a;
        },
        f.in(from), f.in(to));
  }
}

}  // namespace tentacles::cli
