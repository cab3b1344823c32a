// Test support: reads tests/data/us1976_table.csv (rows of the published US Standard
// Atmosphere 1976 tables; see the provenance line at the top of that file).
//
// Each row gives both altitudes, each rounded to 1 m. Only one of them is the altitude
// the row was tabulated at: the geometric one when it is a multiple of 500 m (the
// geometric-altitude table), otherwise the geopotential one, which then must itself be a
// multiple of 500 m (the geopotential-altitude table). `exact_h_m` is the row's geometric
// altitude recovered from whichever is exact, using the inverse of H = r0·h/(r0 + h):
// h = r0·H/(r0 − H), written out here independently of the library.
#pragma once

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace balsim_test {

struct Us1976Row {
  double h_m, H_m, T_K, p_Pa, rho, a_mps, g_mps2;
  bool geometric_exact;  ///< the row was tabulated at geometric h (else at geopotential H)
  double exact_h_m;      ///< geometric altitude of the row, exact
};

inline bool multiple_of_500(double x) { return std::fmod(std::fabs(x), 500.0) == 0.0; }

inline std::vector<Us1976Row> read_us1976_table() {
  const std::string path = BALSIM_SOURCE_DIR "/tests/data/us1976_table.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  constexpr double r0 = 6356766.0;  // US 1976 effective Earth radius [m]
  std::vector<Us1976Row> rows;
  std::string line;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) { header_seen = true; continue; }  // column names
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() != 8) throw std::runtime_error("bad row in " + path + ": " + line);
    Us1976Row r{v[0], v[1], v[2], v[3], v[4], v[5], v[6], false, 0.0};
    if (multiple_of_500(r.h_m)) {
      r.geometric_exact = true;
      r.exact_h_m = r.h_m;
    } else if (multiple_of_500(r.H_m)) {
      r.exact_h_m = r0 * r.H_m / (r0 - r.H_m);
    } else {
      throw std::runtime_error("row with neither altitude exact in " + path + ": " + line);
    }
    rows.push_back(r);
  }
  return rows;
}

/// Half a unit in the last place of a value printed to `digits` significant figures.
inline double half_unit(double printed, int digits) {
  const double e = std::floor(std::log10(std::fabs(printed)));
  return 0.5 * std::pow(10.0, e - (digits - 1));
}

}  // namespace balsim_test
