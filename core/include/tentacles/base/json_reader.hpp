// The strict JSON reader every project file goes through: duplicate keys and deep nesting
// refused, and typed reads whose errors name the source, the JSON pointer and the value.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace tentacles {

// Parses JSON text, refusing duplicate keys; errors name the source and the position.
nlohmann::json parse_json_strict(const std::string& text, const std::string& source);

// Throws InputError "SOURCE: /pointer = value: what is wrong" (the value cut to 80 characters).
[[noreturn]] void bad_json(const std::string& source, const std::string& ptr,
                           const nlohmann::json& value, const std::string& what);

// Typed reads of one source's values.
struct JsonReader {
  const std::string& source;

  void keys(const nlohmann::json& j, const std::string& ptr,
            const std::set<std::string>& allowed) const;
  double number(const nlohmann::json& j, const std::string& ptr) const;
  double positive(const nlohmann::json& j, const std::string& ptr) const;
  double non_negative(const nlohmann::json& j, const std::string& ptr) const;
  Eigen::Vector2d point(const nlohmann::json& j, const std::string& ptr) const;
  std::vector<Eigen::Vector2d> points(const nlohmann::json& j, const std::string& ptr,
                                      std::size_t min_count) const;
  bool boolean(const nlohmann::json& j, const std::string& ptr) const;
  std::string string(const nlohmann::json& j, const std::string& ptr) const;
  int integer(const nlohmann::json& j, const std::string& ptr) const;
};

}  // namespace tentacles
