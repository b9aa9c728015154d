// One field table per parameter struct: each field's name, member, unit, help and the rule its
// value obeys, written once. The table drives the overrides read from JSON (scenario files), the
// JSON the results record, the validation messages and the command-line flags, so a field can
// be neither forgotten in one of them nor spelled two ways.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "tentacles/base/enum_table.hpp"

namespace tentacles {

// What a value must satisfy; messages read "<section> <name> = <value> must be ...".
struct Rule {
  enum class Kind { finite, positive, non_negative, range, one_of };
  Kind kind{Kind::finite};
  double lo{0.0}, hi{0.0};           // range: [lo, hi]
  std::vector<std::string> choices;  // one_of (text fields)

  static Rule finite() { return {}; }
  static Rule positive() { return {Kind::positive, 0, 0, {}}; }
  static Rule non_negative() { return {Kind::non_negative, 0, 0, {}}; }
  static Rule range(double lo, double hi) { return {Kind::range, lo, hi, {}}; }
  static Rule one_of(std::vector<std::string> c) { return {Kind::one_of, 0, 0, std::move(c)}; }
};

// An enum member, read and written by its name (enum_table.hpp); set() takes only a name of the
// field's rule's choices.
struct EnumRef {
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;
};

// The value a field holds, as its rules and JSON see it (an enum: its name).
template <class V>
const V& field_value(V* v) {
  return *v;
}
inline std::string field_value(const EnumRef& e) {
  return e.get();
}

template <class T>
struct Field {
  using Ref = std::variant<double*, int*, bool*, std::string*, EnumRef>;
  const char* name;  // snake_case: the JSON key; the flag is --name with '-' for '_'
  const char* unit;  // "" when it has none
  const char* help;
  Rule rule;
  std::function<Ref(T&)> ref;  // the member in an object

  Ref in(T& t) const { return ref(t); }
  Ref in(const T& t) const { return ref(const_cast<T&>(t)); }  // read only
};

template <class T>
struct FieldTable {
  const char* section;  // "fan", "planner", ...: the scenario key and the messages' prefix
  std::vector<Field<T>> fields;
};

// A field for a member, or for a member of a member (`outer.inner`).
template <class T, class V>
requires(!std::is_enum_v<V>) Field<T> field(const char* name, V T::*member, const char* unit,
                                            const char* help, Rule rule = Rule::finite()) {
  return {name, unit, help, std::move(rule),
          [member](T& t) -> typename Field<T>::Ref { return &(t.*member); }};
}
// An enum member: one of its table's names.
template <class T, NamedEnum E>
Field<T> field(const char* name, E T::*member, const char* unit, const char* help) {
  return {name, unit, help, Rule::one_of(enum_choices<E>()),
          [member](T& t) -> typename Field<T>::Ref {
            E* e = &(t.*member);
            return EnumRef{[e] { return to_string(*e); },
                           [e](const std::string& n) { *e = parse_enum<E>(n, "value"); }};
          }};
}
template <class T, class S, class V>
Field<T> field(const char* name, S T::*outer, V S::*inner, const char* unit, const char* help,
               Rule rule = Rule::finite()) {
  return {name, unit, help, std::move(rule),
          [outer, inner](T& t) -> typename Field<T>::Ref { return &((t.*outer).*inner); }};
}

// The fields of a member struct, reached through `outer` (its names unchanged).
template <class T, class S>
std::vector<Field<T>> nested(S T::*outer, const FieldTable<S>& inner) {
  std::vector<Field<T>> out;
  for (const Field<S>& f : inner.fields)
    out.push_back({f.name, f.unit, f.help, f.rule,
                   [outer, ref = f.ref](T& t) -> typename Field<T>::Ref { return ref(t.*outer); }});
  return out;
}

// "" when v obeys the rule, else what it must be ("must be > 0", "is not one of a, b").
std::string violation(const Rule& rule, double v);
std::string violation(const Rule& rule, const std::string& v);
// Throws InputError for the first field that breaks its rule.
void check_field(const char* section, const char* name, const Rule& rule, double v);
void check_field(const char* section, const char* name, const Rule& rule, const std::string& v);
template <class T>
void check_fields(const FieldTable<T>& table, const T& t) {
  for (const Field<T>& f : table.fields)
    std::visit([&](auto v) { check_field(table.section, f.name, f.rule, field_value(v)); },
               f.in(t));
}

// JSON reading: "FILE: /pointer = value: what is wrong" for a wrong type or an unknown key.
void read_value(const nlohmann::json& j, const std::string& ptr, const std::string& source,
                double& v);
void read_value(const nlohmann::json& j, const std::string& ptr, const std::string& source, int& v);
void read_value(const nlohmann::json& j, const std::string& ptr, const std::string& source,
                bool& v);
void read_value(const nlohmann::json& j, const std::string& ptr, const std::string& source,
                std::string& v);
[[noreturn]] void unknown_key(const nlohmann::json& value, const std::string& ptr,
                              const std::string& source);
[[noreturn]] void bad_value(const nlohmann::json& value, const std::string& ptr,
                            const std::string& source, const std::string& what);
[[noreturn]] void not_an_object(const nlohmann::json& value, const std::string& ptr,
                                const std::string& source);

// Applies the object `j` onto `t` by field name; a value that breaks its rule is refused with its
// JSON pointer (rules between fields are validate()'s).
template <class T>
void apply_json(const FieldTable<T>& table, const nlohmann::json& j, const std::string& ptr,
                const std::string& source, T& t) {
  if (!j.is_object()) not_an_object(j, ptr, source);
  for (const auto& item : j.items()) {
    const Field<T>* f = nullptr;
    for (const Field<T>& c : table.fields)
      if (item.key() == c.name) f = &c;
    if (!f) unknown_key(item.value(), ptr + "/" + item.key(), source);
    std::visit(
        [&](auto v) {
          if constexpr (std::is_same_v<decltype(v), EnumRef>) {
            std::string name;
            read_value(item.value(), ptr + "/" + item.key(), source, name);
            const std::string wrong = violation(f->rule, name);
            if (!wrong.empty()) bad_value(item.value(), ptr + "/" + item.key(), source, wrong);
            v.set(name);
          } else {
            read_value(item.value(), ptr + "/" + item.key(), source, *v);
            const std::string wrong = violation(f->rule, *v);
            if (!wrong.empty()) bad_value(item.value(), ptr + "/" + item.key(), source, wrong);
          }
        },
        f->in(t));
  }
}

// Every field as a JSON object (what result files record).
template <class T>
nlohmann::json to_json(const FieldTable<T>& table, const T& t) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field<T>& f : table.fields)
    std::visit([&](auto v) { j[f.name] = field_value(v); }, f.in(t));
  return j;
}

}  // namespace tentacles
