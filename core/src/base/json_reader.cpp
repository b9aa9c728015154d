#include "tentacles/base/json_reader.hpp"

#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

using nlohmann::json;

void bad_json(const std::string& source, const std::string& ptr, const json& value,
              const std::string& what) {
  std::string v = value.dump();
  if (v.size() > 80) v = v.substr(0, 77) + "...";
  throw InputError(source + ": " + (ptr.empty() ? "/" : ptr) + " = " + v + ": " + what);
}

void JsonReader::keys(const json& j, const std::string& ptr,
                      const std::set<std::string>& allowed) const {
  if (!j.is_object()) bad_json(source, ptr, j, "must be an object");
  for (const auto& [k, v] : j.items())
    if (!allowed.count(k)) bad_json(source, ptr + "/" + k, v, "unknown key");
}
double JsonReader::number(const json& j, const std::string& ptr) const {
  if (!j.is_number()) bad_json(source, ptr, j, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) bad_json(source, ptr, j, "must be finite");
  return v;
}
double JsonReader::positive(const json& j, const std::string& ptr) const {
  const double v = number(j, ptr);
  if (!(v > 0)) bad_json(source, ptr, j, "must be > 0");
  return v;
}
double JsonReader::non_negative(const json& j, const std::string& ptr) const {
  const double v = number(j, ptr);
  if (!(v >= 0)) bad_json(source, ptr, j, "must be >= 0");
  return v;
}
Eigen::Vector2d JsonReader::point(const json& j, const std::string& ptr) const {
  if (!j.is_array() || j.size() != 2) bad_json(source, ptr, j, "must be a point [x, y]");
  return {number(j[0], ptr + "/0"), number(j[1], ptr + "/1")};
}
std::vector<Eigen::Vector2d> JsonReader::points(const json& j, const std::string& ptr,
                                                std::size_t min_count) const {
  if (!j.is_array()) bad_json(source, ptr, j, "must be a list of points");
  if (j.size() < min_count)
    bad_json(source, ptr, j, "needs at least " + std::to_string(min_count) + " points");
  if (j.size() > kMaxPolylinePoints)
    bad_json(source, ptr, json(j.size()),
             "more than " + std::to_string(kMaxPolylinePoints) + " points");
  std::vector<Eigen::Vector2d> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(point(j[i], ptr + "/" + std::to_string(i)));
  return out;
}
bool JsonReader::boolean(const json& j, const std::string& ptr) const {
  if (!j.is_boolean()) bad_json(source, ptr, j, "must be true or false");
  return j.get<bool>();
}
std::string JsonReader::string(const json& j, const std::string& ptr) const {
  if (!j.is_string()) bad_json(source, ptr, j, "must be a string");
  return j.get<std::string>();
}
int JsonReader::integer(const json& j, const std::string& ptr) const {
  if (!j.is_number_integer()) bad_json(source, ptr, j, "must be an integer");
  const auto v = j.get<long long>();
  if (v < -1'000'000'000LL || v > 1'000'000'000LL) bad_json(source, ptr, j, "out of range");
  return static_cast<int>(v);
}

json parse_json_strict(const std::string& text, const std::string& source) {
  std::vector<std::set<std::string>> stack;
  std::string duplicate;
  int depth_of_duplicate = -1;
  const json::parser_callback_t cb = [&](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start)
      stack.emplace_back();
    else if (event == json::parse_event_t::object_end) {
      if (!stack.empty()) stack.pop_back();
    } else if (event == json::parse_event_t::key && !stack.empty() && duplicate.empty()) {
      const std::string k = parsed.get<std::string>();
      if (!stack.back().insert(k).second) {
        duplicate = k;
        depth_of_duplicate = depth;
      }
    }
    return true;
  };
  // Nesting deeper than any scenario needs is refused before parsing (the parser recurses).
  constexpr int kMaxDepth = 64;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      escaped = !escaped && c == '\\';
      if (c == '"' && !escaped) in_string = false;
      if (c != '\\') escaped = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        throw InputError(source + ": malformed JSON: nesting deeper than " +
                         std::to_string(kMaxDepth) + " levels at byte " + std::to_string(i + 1));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  json j;
  try {
    j = json::parse(text, cb);
  } catch (const json::exception& e) {  // syntax, number overflow (1e999), invalid UTF-8, ...
    throw InputError(source + ": malformed JSON: " + printable(e.what()));
  }
  if (!duplicate.empty())
    throw InputError(source + ": duplicate key '" + duplicate + "' (object at depth " +
                     std::to_string(depth_of_duplicate) + ")");
  return j;
}

}  // namespace tentacles
