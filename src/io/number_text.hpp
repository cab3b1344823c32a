// balsim — internal: strict text ↔ double conversion for the vehicle-file readers/writer.
// Locale-independent (std::from_chars / std::to_chars); the writer's shortest form reads
// back to the identical double.
#pragma once

#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

namespace balsim::detail {

/// The whole of `s` as a number: optional sign, decimal or exponent form; also the YAML
/// spellings .inf/.Inf/.INF/.nan/.NaN/.NAN (and inf, nan), which give non-finite values so
/// the caller can report them as "not finite" rather than "not a number".
inline bool parse_double(std::string_view s, double& out) {
  if (s.empty()) return false;
  bool neg = false;
  std::string_view body = s;
  if (body.front() == '+' || body.front() == '-') {
    neg = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body.empty()) return false;
  if (body == ".inf" || body == ".Inf" || body == ".INF" || body == "inf" || body == "Inf") {
    out = neg ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  if (body == ".nan" || body == ".NaN" || body == ".NAN" || body == "nan" || body == "NaN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (body.front() == '+' || body.front() == '-') return false;  // "+-1"
  double v = 0;
  const char* b = body.data();
  const char* e = b + body.size();
  auto [p, ec] = std::from_chars(b, e, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {  // overflow → ±inf, reported as not finite
    out = neg ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return p == e;
  }
  if (ec != std::errc() || p != e) return false;
  out = neg ? -v : v;
  return true;
}

/// Shortest decimal text that reads back to exactly `v` (e.g. "0.1", "1e-05", "300").
inline std::string shortest(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;  // 64 chars always suffice for a double
  return std::string(buf, p);
}

}  // namespace balsim::detail
