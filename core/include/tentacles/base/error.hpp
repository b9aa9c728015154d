// One error type for everything a user can get wrong: configuration, files, command-line values.
// The command line turns it into one message on stderr and exit code 2.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tentacles {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// Formats a value for an error message: the shortest text that reads back as the same double.
inline std::string show(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), res.ptr);
}

// `name = value must be ...`: the message form every validator uses.
[[noreturn]] inline void fail_value(const std::string& name, double value,
                                    const std::string& requirement) {
  throw InputError(name + " = " + show(value) + " " + requirement);
}

// Offending text quoted in a message: control bytes escaped, at most `max` characters, so that
// an error stays one line whatever the file holds.
inline std::string printable(const std::string& s, std::size_t max = 80) {
  std::string out;
  for (const unsigned char c : s.substr(0, max)) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (s.size() > max) out += "...";
  return out;
}

// The longest polyline any reader accepts (road centerlines, references, polygons, track CSVs,
// lanelet bounds): beyond it a closed loop would no longer run in bounded time.
inline constexpr std::size_t kMaxPolylinePoints = 100'000;

inline void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) fail_value(name, value, "must be a finite number");
}

inline void require_positive(const std::string& name, double value) {
  require_finite(name, value);
  if (!(value > 0.0)) fail_value(name, value, "must be > 0");
}

inline void require_non_negative(const std::string& name, double value) {
  require_finite(name, value);
  if (!(value >= 0.0)) fail_value(name, value, "must be >= 0");
}

inline void require_range(const std::string& name, double value, double lo, double hi) {
  require_finite(name, value);
  if (!(value >= lo && value <= hi))
    fail_value(name, value, "must be in [" + show(lo) + ", " + show(hi) + "]");
}

}  // namespace tentacles
