// balsim — internal to the CLI: checks of numeric options whose messages say the rule in a few
// words ("--rtol: must be > 0 (got 0)", "--tables: must be between 0 and 6 (got 9)") instead of
// CLI11's own range text, which prints the largest double in full (300 digits).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "balsim/error.hpp"

namespace balsim::cli {

namespace detail {

/// The option's text as a number; NaN when it is not one (CLI11's conversion then reports it).
inline double option_number(const std::string& text) {
  const char* s = text.c_str();
  char* end = nullptr;
  const double x = std::strtod(s, &end);
  return end == s || *end != '\0' ? std::numeric_limits<double>::quiet_NaN() : x;
}

/// A validator: `ok(x)` or the message "<rule> (got TEXT)".
template <class Ok>
CLI::Validator number_check(std::string rule, Ok ok) {
  return CLI::Validator(
      [rule, ok](std::string& text) -> std::string {
        const double x = option_number(text);
        if (std::isnan(x) || ok(x)) return {};
        return rule + " (got " + text + ")";
      },
      "", "");
}

}  // namespace detail

/// x > 0.
inline CLI::Validator positive_number() {
  return detail::number_check("must be > 0", [](double x) { return x > 0.0; });
}
/// x ≥ 0.
inline CLI::Validator non_negative_number() {
  return detail::number_check("must be >= 0", [](double x) { return x >= 0.0; });
}
/// 0 < x ≤ hi.
inline CLI::Validator positive_at_most(double hi) {
  return detail::number_check("must be > 0 and at most " + message_number(hi, 12),
                              [hi](double x) { return x > 0.0 && x <= hi; });
}
/// lo ≤ x ≤ hi.
inline CLI::Validator number_range(double lo, double hi) {
  return detail::number_check("must be between " + message_number(lo, 12) + " and " + message_number(hi, 12),
                              [lo, hi](double x) { return x >= lo && x <= hi; });
}

}  // namespace balsim::cli
