// balsim — FORTRAN Fw.d / Iw input editing of one card-image field (deck.hpp).
//
// Rules (docs/deck-format.md §2):
//   * leading blanks are ignored; an all-blank field is 0;
//   * Fw.d: sign, digits, optional decimal point, optional exponent ("E±n", "D±n" or a bare
//     "±n"); with no decimal point the last d digits of the mantissa are the fraction;
//   * Iw: sign and digits only;
//   * embedded or trailing blanks: the IBM FORTRAN IV compilers the listing was written for
//     read them as zeros, later compilers (BLANK='NULL') ignore them. A field whose value
//     depends on that choice is rejected as ambiguous; otherwise both readings agree.
#include <cctype>
#include <charconv>
#include <string>
#include <string_view>

#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"

namespace balsim {
namespace {

struct Parsed {
  bool ok = false;
  double value = 0;
  std::string error;
};

Parsed fail(std::string why) { return {false, 0.0, std::move(why)}; }

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Checks the characters of the raw field; returns "" when all are acceptable.
std::string bad_character(std::string_view text, bool real) {
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\t') return "a tab character (card images need blanks to keep the columns)";
    if (u < 32 || u > 126) return "a control or non-ASCII byte";
    if (c == ' ' || is_digit(c) || c == '+' || c == '-') continue;
    if (real && (c == '.' || c == 'E' || c == 'e' || c == 'D' || c == 'd')) continue;
    if (std::isalpha(u)) return std::string("the letter '") + c + "'";
    return std::string("the character '") + c + "'";
  }
  return "";
}

// Real grammar on a blank-free string.
Parsed parse_real(std::string_view s, int d) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  std::string digits;
  bool negative = false, point = false;
  std::size_t fraction = 0;
  if (i < n && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  while (i < n && is_digit(s[i])) digits += s[i++];
  if (i < n && s[i] == '.') {
    point = true;
    ++i;
    while (i < n && is_digit(s[i])) { digits += s[i++]; ++fraction; }
  }
  if (digits.empty()) return fail("no digits before the exponent or sign");
  long exponent = 0;
  if (i < n) {
    const char c = s[i];
    if (c == 'E' || c == 'e' || c == 'D' || c == 'd') ++i;
    else if (c != '+' && c != '-') return fail(std::string("'") + c + "' after the number");
    bool eneg = false;
    if (i < n && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    std::string ed;
    while (i < n && is_digit(s[i])) ed += s[i++];
    if (ed.empty()) return fail("an exponent without digits");
    if (i != n) return fail(std::string("'") + s[i] + "' after the exponent");
    if (ed.size() > 5) return fail("an exponent out of range");
    exponent = std::stol(ed) * (eneg ? -1 : 1);
  }
  const long scale = exponent - static_cast<long>(point ? fraction : static_cast<std::size_t>(d));
  const std::string number = (negative ? "-" : "") + digits + "e" + std::to_string(scale);
  double v = 0;
  const auto r = std::from_chars(number.data(), number.data() + number.size(), v);
  if (r.ec != std::errc() || r.ptr != number.data() + number.size())
    return fail("a value out of the range of a double");
  return {true, v, ""};
}

Parsed parse_integer(std::string_view s) {
  std::size_t i = 0;
  bool negative = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  if (i == s.size()) return fail("a sign without digits");
  long v = 0;
  for (; i < s.size(); ++i) {
    if (!is_digit(s[i])) return fail(std::string("'") + s[i] + "' in an integer field");
    if (v > 100000000L) return fail("an integer out of range");
    v = v * 10 + (s[i] - '0');
  }
  return {true, static_cast<double>(negative ? -v : v), ""};
}

template <class Parse>
DeckField decode(std::string_view text, bool real, Parse parse) {
  DeckField f;
  if (const std::string bad = bad_character(text, real); !bad.empty()) {
    f.error = "contains " + bad;
    return f;
  }
  const std::size_t first = text.find_first_not_of(' ');
  if (first == std::string_view::npos) {
    f.ok = f.blank = true;
    return f;
  }
  const std::string_view t = text.substr(first);
  std::string ignored, zeros;  // blanks ignored / blanks read as zeros
  for (char c : t) {
    if (c != ' ') ignored += c;
    zeros += (c == ' ') ? '0' : c;
  }
  const Parsed a = parse(ignored);
  if (!a.ok) {
    f.error = "is not a number: " + a.error;
    return f;
  }
  if (zeros != ignored) {
    const Parsed z = parse(zeros);
    if (!z.ok || z.value != a.value) {
      f.error = "has ambiguous embedded/trailing blanks: read as zeros (IBM FORTRAN IV) it is " +
                (z.ok ? message_number(z.value, 10) : std::string("not a number")) +
                ", with blanks ignored it is " + message_number(a.value, 10) +
                "; right-justify the number" + (real ? " or write its decimal point" : "");
      return f;
    }
  }
  f.ok = true;
  f.value = a.value;
  return f;
}

}  // namespace

DeckField decode_f_field(std::string_view text, int fraction_digits) {
  return decode(text, true, [fraction_digits](std::string_view s) {
    return parse_real(s, fraction_digits);
  });
}

DeckField decode_i_field(std::string_view text) {
  return decode(text, false, [](std::string_view s) { return parse_integer(s); });
}

}  // namespace balsim
