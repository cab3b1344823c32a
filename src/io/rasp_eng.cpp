// balsim — RASP .eng and CSV thrust-curve readers (see balsim/io/rasp_eng.hpp).
#include "balsim/io/rasp_eng.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

#include "balsim/error.hpp"
#include "number_text.hpp"

namespace balsim {
namespace {

std::vector<std::string> split(const std::string& s, bool commas) {
  std::vector<std::string> out;
  std::string cur;
  bool have = false;
  for (char c : s) {
    const bool sep = commas ? c == ',' : std::isspace(static_cast<unsigned char>(c)) != 0;
    if (sep) {
      if (commas || have) out.push_back(cur);
      cur.clear();
      have = false;
    } else if (!(commas && std::isspace(static_cast<unsigned char>(c)))) {
      cur += c;
      have = true;
    }
  }
  if (have || (commas && !out.empty())) out.push_back(cur);
  return out;
}

std::string strip_comment(const std::string& line, char mark) {
  std::string s = line.substr(0, line.find(mark));
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  if (!s.empty() && s.front() == '\xEF' && s.rfind("\xEF\xBB\xBF", 0) == 0) s.erase(0, 3);  // BOM
  return s;
}

bool all_blank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& key,
                       const std::string& problem) {
  throw InputError(file, line, 1, key, problem);
}

/// Appends one data point after the checks common to both formats.
void add_point(ThrustCurve& c, const std::vector<std::string>& f, int line, const char* fmt) {
  if (f.size() != 2)
    fail(c.source, line, "data", "has " + std::to_string(f.size()) + " fields; expected " + fmt);
  double t = 0, T = 0;
  if (!detail::parse_double(f[0], t))
    fail(c.source, line, "t_s", "'" + f[0] + "' is not a number; expected a time in s");
  if (!detail::parse_double(f[1], T))
    fail(c.source, line, "thrust_N", "'" + f[1] + "' is not a number; expected a thrust in N");
  if (!std::isfinite(t) || !std::isfinite(T))
    fail(c.source, line, "data", "non-finite value; expected finite numbers");
  if (t < 0) fail(c.source, line, "t_s", "negative time; expected t >= 0 s");
  if (T < 0) fail(c.source, line, "thrust_N", "negative thrust; expected thrust >= 0 N");
  if (!c.t_s.empty() && !(t > c.t_s.back()))
    fail(c.source, line, "t_s",
         "time " + detail::shortest(t) + " s does not exceed the previous point's " +
             detail::shortest(c.t_s.back()) + " s; expected strictly increasing times");
  c.t_s.push_back(t);
  c.thrust_N.push_back(T);
}

void require_points(const ThrustCurve& c, int last_line) {
  if (c.t_s.size() < 2)
    fail(c.source, last_line, "data",
         "has " + std::to_string(c.t_s.size()) + " thrust point(s); expected at least 2");
}

double header_number(const ThrustCurve& c, int line, const std::string& field, const char* what) {
  double v = 0;
  if (!detail::parse_double(field, v) || !std::isfinite(v) || v < 0)
    fail(c.source, line, "header",
         std::string(what) + " '" + field + "' is not a number >= 0; expected the RASP header "
         "NAME DIAMETER_mm LENGTH_mm DELAYS PROPELLANT_kg TOTAL_kg MAKER");
  return v;
}

}  // namespace

ThrustCurve parse_rasp_eng(std::istream& in, const std::string& source_name) {
  ThrustCurve c;
  c.source = source_name;
  std::string raw;
  int line = 0;
  bool header = false;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string s = strip_comment(raw, ';');
    if (all_blank(s)) continue;
    const auto f = split(s, false);
    if (!header) {
      if (f.size() < 7)
        fail(c.source, line, "header",
             "has " + std::to_string(f.size()) + " fields; expected 7: NAME DIAMETER_mm "
             "LENGTH_mm DELAYS PROPELLANT_kg TOTAL_kg MAKER");
      c.name = f[0];
      c.diameter_m = header_number(c, line, f[1], "diameter") / 1000.0;
      c.length_m = header_number(c, line, f[2], "length") / 1000.0;
      c.delays = f[3];
      c.propellant_mass_kg = header_number(c, line, f[4], "propellant mass");
      c.total_mass_kg = header_number(c, line, f[5], "total mass");
      for (std::size_t i = 6; i < f.size(); ++i) c.maker += (i > 6 ? " " : "") + f[i];
      if (c.propellant_mass_kg > 0 && c.total_mass_kg <= c.propellant_mass_kg)
        fail(c.source, line, "header",
             "total mass does not exceed propellant mass; expected TOTAL_kg > PROPELLANT_kg");
      header = true;
      continue;
    }
    double probe = 0;
    if (!detail::parse_double(f[0], probe))
      fail(c.source, line, "data",
           "'" + f[0] + "' starts a second motor or is not a number; expected 't_s thrust_N' "
           "(only single-motor .eng files are supported)");
    add_point(c, f, line, "2: t_s thrust_N");
  }
  if (!header)
    fail(c.source, line, "header",
         std::string(line == 0 ? "the file is empty" : "no header line") + "; expected a RASP .eng motor");
  if (!c.t_s.empty() && c.t_s.front() > 0) {  // RASP: thrust rises linearly from (0, 0)
    c.t_s.insert(c.t_s.begin(), 0.0);
    c.thrust_N.insert(c.thrust_N.begin(), 0.0);
    c.prepended_origin = true;
  }
  require_points(c, line);
  return c;
}

ThrustCurve parse_thrust_csv(std::istream& in, const std::string& source_name) {
  ThrustCurve c;
  c.source = source_name;
  std::string raw;
  int line = 0, first_data_line = 0;
  bool seen_row = false;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string s = strip_comment(raw, '#');
    if (all_blank(s)) continue;
    const auto f = split(s, true);
    double probe = 0;
    if (!seen_row && !f.empty() && !detail::parse_double(f[0], probe)) {  // header row
      seen_row = true;
      continue;
    }
    seen_row = true;
    if (first_data_line == 0) first_data_line = line;
    add_point(c, f, line, "2: t_s, thrust_N");
  }
  if (!c.t_s.empty() && c.t_s.front() != 0.0)
    fail(c.source, first_data_line, "t_s",
         "first time is " + detail::shortest(c.t_s.front()) +
             " s; expected a thrust table starting at t = 0 s (ignition)");
  require_points(c, line);
  return c;
}

ThrustCurve read_thrust_file(const std::string& path) {
  std::string ext;
  const auto slash = path.find_last_of('/'), dot = path.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext != ".eng" && ext != ".csv")
    throw InputError(path, 0, 0, "", "unknown thrust file type '" + ext +
                                         "'; expected a RASP .eng or a .csv file");
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, 0, "", "cannot open thrust file");
  return ext == ".eng" ? parse_rasp_eng(f, path) : parse_thrust_csv(f, path);
}

double total_impulse(const std::vector<double>& t_s, const std::vector<double>& thrust_N) {
  double sum = 0;
  for (std::size_t i = 1; i < t_s.size() && i < thrust_N.size(); ++i)
    sum += 0.5 * (thrust_N[i] + thrust_N[i - 1]) * (t_s[i] - t_s[i - 1]);
  return sum;
}

}  // namespace balsim
