#include "tentacles/base/field_table.hpp"

#include <cmath>

#include "tentacles/base/error.hpp"
#include "tentacles/base/json_reader.hpp"

namespace tentacles {

using nlohmann::json;

std::string violation(const Rule& rule, double v) {
  if (rule.kind == Rule::Kind::one_of) return "";
  if (!std::isfinite(v)) return "must be a finite number";
  switch (rule.kind) {
    case Rule::Kind::positive:
      return v > 0.0 ? "" : "must be > 0";
    case Rule::Kind::non_negative:
      return v >= 0.0 ? "" : "must be >= 0";
    case Rule::Kind::range:
      return v >= rule.lo && v <= rule.hi
                 ? ""
                 : "must be in [" + show(rule.lo) + ", " + show(rule.hi) + "]";
    default:
      return "";
  }
}

std::string violation(const Rule& rule, const std::string& v) {
  if (rule.kind != Rule::Kind::one_of) return "";
  std::string list;
  for (const std::string& c : rule.choices) {
    if (c == v) return "";
    list += (list.empty() ? "" : ", ") + c;
  }
  return "is not one of " + list;
}

void check_field(const char* section, const char* name, const Rule& rule, double v) {
  const std::string wrong = violation(rule, v);
  if (!wrong.empty()) fail_value(std::string(section) + " " + name, v, wrong);
}

void check_field(const char* section, const char* name, const Rule& rule, const std::string& v) {
  const std::string wrong = violation(rule, v);
  if (!wrong.empty())
    throw InputError(std::string(section) + " " + name + " = '" + printable(v) + "' " + wrong);
}

void read_value(const json& j, const std::string& ptr, const std::string& source, double& v) {
  v = JsonReader{source}.number(j, ptr);
}
void read_value(const json& j, const std::string& ptr, const std::string& source, int& v) {
  v = JsonReader{source}.integer(j, ptr);
}
void read_value(const json& j, const std::string& ptr, const std::string& source, bool& v) {
  v = JsonReader{source}.boolean(j, ptr);
}
void read_value(const json& j, const std::string& ptr, const std::string& source, std::string& v) {
  v = JsonReader{source}.string(j, ptr);
}

void unknown_key(const json& value, const std::string& ptr, const std::string& source) {
  bad_json(source, ptr, value, "unknown key");
}

void bad_value(const json& value, const std::string& ptr, const std::string& source,
               const std::string& what) {
  bad_json(source, ptr, value, what);
}

void not_an_object(const json& value, const std::string& ptr, const std::string& source) {
  bad_json(source, ptr, value, "must be an object");
}

}  // namespace tentacles
