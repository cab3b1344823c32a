// The OUTPU tables (include/balsim/legacy/tables.hpp, docs/output-tables.md): headers and units
// as the 1983 listing prints them, imperial vs metric conversion by hand, rows at the DELPT
// interval, hand-computed mass properties and thrust, and the tabulated rates against finite
// differences of the tabulated states.
#define BOOST_TEST_MODULE tables
#include <boost/test/unit_test.hpp>

#include "cli_helpers.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "balsim/legacy/tables.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/simulation.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
namespace fs = std::filesystem;
using fixture::edit;
using fixture::kMinimal;

namespace {

const std::string kSrc = BALSIM_SOURCE_DIR;
const std::string kBin = BALSIM_BINARY;

/// kMinimal (a 15 kg rocket, 5000 N for 1 s, spinning at 360 deg/s, an off-axis motor case)
/// with a time limit, a sample interval and a constant wind of (3, 4, 0) m/s in F_I.
std::string vehicle_text(double sample_dt) {
  return edit(kMinimal, "name: minimal\n",
              "name: minimal\nsimulation: {t_stop_s: 60, sample_dt_s: " + std::to_string(sample_dt) +
                  "}\nenvironment:\n  wind: [[0, 3, 4, 0]]\n");
}

struct Flight {
  Vehicle v;
  std::unique_ptr<SixDof> sys;
  FlightResult r;
};

Flight fly(const std::string& text) {
  Flight f;
  f.v = parse_vehicle_yaml(text, "t.yaml", "");
  f.sys = std::make_unique<SixDof>(f.v);
  RunOptions opt;
  opt.sample_dt = f.v.sim.sample_dt_s;
  f.r = simulate(*f.sys, opt);
  return f;
}

/// The numbers of each table of a tables.txt: table number → rows.
std::map<int, std::vector<std::vector<double>>> parse_tables(const std::string& text) {
  std::map<int, std::vector<std::vector<double>>> out;
  std::istringstream in(text);
  int current = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("TABLE ", 0) == 0) { current = std::stoi(line.substr(6)); continue; }
    if (current == 0 || line.empty()) continue;
    std::istringstream ls(line);
    std::vector<double> row;
    for (std::string w; ls >> w;) {
      try { row.push_back(std::stod(w)); } catch (...) { row.clear(); break; }  // a header line
    }
    if (!row.empty()) out[current].push_back(row);
  }
  return out;
}

/// The two header lines (names, units) of table `n` in a tables.txt.
std::pair<std::vector<std::string>, std::vector<std::string>> headers(const std::string& text, int n) {
  std::istringstream in(text);
  auto words = [](const std::string& l) {
    std::istringstream s(l);
    std::vector<std::string> w;
    for (std::string x; s >> x;) w.push_back(x);
    return w;
  };
  for (std::string line; std::getline(in, line);)
    if (line.rfind("TABLE " + std::to_string(n) + " ", 0) == 0) {
      std::string names, units;
      std::getline(in, names);
      std::getline(in, units);
      return {words(names), words(units)};
    }
  return {};
}

int run(const std::string& args, const fs::path& log) { return balsim::testing::run_balsim(args, log); }

using balsim::testing::slurp;

using Words = std::vector<std::string>;

}  // namespace

BOOST_AUTO_TEST_CASE(headers_and_units_follow_outpu) {
  // Names: OUTPU's FORMAT statements 101, 110, 120, 130, 140, 150 (blanks inside names dropped:
  // "DYN. PRESS" → DYN.PRESS, "C. G" → C.G). Units: FORMATs 101/102, 121/122, 131/132, 141/142,
  // 151/152 (imperial/metric; table 2's FORMAT 110 has angles only, table 5's FPS is written FT/S).
  const Words names[6] = {
      {"TIME", "RANGE", "CROSS-R", "ALT", "VELOC", "ELEV", "AZIM", "U-DOT", "ASP-ELV", "ASP-AZ"},
      {"TIME", "THETA", "PSI", "PHI", "P", "Q", "R", "P-DOT", "Q-DOT", "R-DOT"},
      {"TIME", "ALPHA", "BETA", "DYN.PRESS", "MACH", "WGHT", "C.G", "C.P", "WIND-X", "WIND-Y", "WIND-Z"},
      {"TIME", "FX-AERO", "FY-AERO", "FZ-AERO", "FX-THR", "FY-THR", "FZ-THR", "TX-AERO", "TY-AERO", "TZ-AERO",
       "TX-THR", "TY-THR", "TZ-THR"},
      {"TIME", "COUP-L", "COUP-M", "COUP-N", "DAMP-L", "DAMP-M", "DAMP-N", "WW1", "WW2", "WW3"},
      {"TIME", "WEIGHT", "X-CG", "Y-CG", "Z-CG", "I-XX", "I-YY", "I-ZZ", "I-XY", "I-XZ", "I-YZ"}};
  const Words imperial[6] = {
      {"(SEC)", "(FT)", "(FT)", "(FT)", "(FT/S)", "(DEG)", "(DEG)", "(FT/S2)", "(DEG)", "(DEG)"},
      {"(SEC)", "(DEG)", "(DEG)", "(DEG)", "(DEG/S)", "(DEG/S)", "(DEG/S)", "(DEG/S2)", "(DEG/S2)", "(DEG/S2)"},
      {"(SEC)", "(DEG)", "(DEG)", "(LB/FT2)", "(-)", "(LB)", "(FT)", "(FT)", "(FT/S)", "(FT/S)", "(FT/S)"},
      {"(SEC)", "(LB)", "(LB)", "(LB)", "(LB)", "(LB)", "(LB)", "(LB*FT)", "(LB*FT)", "(LB*FT)", "(LB*FT)",
       "(LB*FT)", "(LB*FT)"},
      {"(SEC)", "(LB*FT)", "(LB*FT)", "(LB*FT)", "(LB*FT)", "(LB*FT)", "(LB*FT)", "(FT/S)", "(FT/S)", "(FT/S)"},
      {"(SEC)", "(LB)", "(FT)", "(FT)", "(FT)", "(SL*FT2)", "(SL*FT2)", "(SL*FT2)", "(SL*FT2)", "(SL*FT2)",
       "(SL*FT2)"}};
  const Words metric[6] = {
      {"(SEC)", "(M)", "(M)", "(M)", "(M/S)", "(DEG)", "(DEG)", "(M/S2)", "(DEG)", "(DEG)"},
      imperial[1],
      {"(SEC)", "(DEG)", "(DEG)", "(N/M2)", "(-)", "(KG)", "(M)", "(M)", "(M/S)", "(M/S)", "(M/S)"},
      {"(SEC)", "(N)", "(N)", "(N)", "(N)", "(N)", "(N)", "(N*M)", "(N*M)", "(N*M)", "(N*M)", "(N*M)", "(N*M)"},
      {"(SEC)", "(N*M)", "(N*M)", "(N*M)", "(N*M)", "(N*M)", "(N*M)", "(M/S)", "(M/S)", "(M/S)"},
      {"(SEC)", "(KG)", "(M)", "(M)", "(M)", "(KG*M2)", "(KG*M2)", "(KG*M2)", "(KG*M2)", "(KG*M2)", "(KG*M2)"}};
  const Flight f = fly(vehicle_text(0.5));
  const std::string imp = tables_text(*f.sys, f.r, 6, UnitSystem::Imperial);
  const std::string met = tables_text(*f.sys, f.r, 6, UnitSystem::Metric);
  BOOST_REQUIRE(output_tables().size() == 6u);
  for (int n = 1; n <= 6; ++n) {
    BOOST_TEST_CONTEXT("table " << n) {
      Words def;
      for (const auto& c : output_tables()[static_cast<std::size_t>(n - 1)].columns) def.push_back(c.name);
      BOOST_TEST(def == names[n - 1]);
      const auto [in, iu] = headers(imp, n);
      BOOST_TEST(in == names[n - 1]);
      BOOST_TEST(iu == imperial[n - 1]);
      const auto [mn, mu] = headers(met, n);
      BOOST_TEST(mn == names[n - 1]);
      BOOST_TEST(mu == metric[n - 1]);
    }
  }
  // --tables 2 writes tables 1 and 2 only.
  const std::string two = tables_text(*f.sys, f.r, 2, UnitSystem::Metric);
  BOOST_TEST(two.find("TABLE 2 ") != std::string::npos);
  BOOST_TEST(two.find("TABLE 3 ") == std::string::npos);
  BOOST_CHECK_THROW(tables_text(*f.sys, f.r, 7, UnitSystem::Metric), std::out_of_range);
}

BOOST_AUTO_TEST_CASE(imperial_is_metric_converted_by_hand) {
  // Factors by hand (exact definitions): 1 ft = 0.3048 m, 1 lb = 0.45359237 kg,
  // 1 lbf = 4.4482216152605 N, 1 lbf·ft = 1 slug·ft² = 4.4482216152605 · 0.3048,
  // 1 lbf/ft² = 4.4482216152605 / 0.3048².
  const double ft = 0.3048, lb = 0.45359237, lbf = 4.4482216152605, lbfft = lbf * ft, psf = lbf / (ft * ft);
  const std::vector<double> per_unit[6] = {
      {1, ft, ft, ft, ft, 1, 1, ft, 1, 1},
      {1, 1, 1, 1, 1, 1, 1, 1, 1, 1},
      {1, 1, 1, psf, 1, lb, ft, ft, ft, ft, ft},
      {1, lbf, lbf, lbf, lbf, lbf, lbf, lbfft, lbfft, lbfft, lbfft, lbfft, lbfft},
      {1, lbfft, lbfft, lbfft, lbfft, lbfft, lbfft, ft, ft, ft},
      {1, lb, ft, ft, ft, lbfft, lbfft, lbfft, lbfft, lbfft, lbfft}};
  const Flight f = fly(vehicle_text(0.5));
  const auto imp = parse_tables(tables_text(*f.sys, f.r, 6, UnitSystem::Imperial));
  const auto met = parse_tables(tables_text(*f.sys, f.r, 6, UnitSystem::Metric));
  for (int n = 1; n <= 6; ++n) {
    const auto& I = imp.at(n);
    const auto& M = met.at(n);
    BOOST_REQUIRE(I.size() == M.size());
    BOOST_REQUIRE(I.size() > 10u);
    for (std::size_t k = 0; k < I.size(); ++k) {
      BOOST_REQUIRE(I[k].size() == per_unit[n - 1].size());
      for (std::size_t j = 0; j < I[k].size(); ++j) {
        const double si = M[k][j], from_imperial = I[k][j] * per_unit[n - 1][j];
        // Tolerance: both texts round to 6 significant digits (≤ 5e-6 relative each).
        BOOST_TEST(std::abs(si - from_imperial) <= 1.1e-5 * std::max(std::abs(si), std::abs(from_imperial)),
                   "table " << n << " row " << k << " column " << j << ": " << si << " vs " << from_imperial);
      }
    }
  }
  // And one value converted by hand: the thrust 5000 N at t = 0.5 s (thrust table flat at
  // 5000 N from 0.1 to 1.0 s, axis along x_B) is 1124.04 lbf.
  const auto& t4 = imp.at(4);
  const auto row = std::find_if(t4.begin(), t4.end(), [](const auto& r) { return std::abs(r[0] - 0.5) < 1e-9; });
  BOOST_REQUIRE(row != t4.end());
  BOOST_TEST((*row)[4] == 1124.04);  // printed with 6 digits: 5000 / 4.4482216152605 = 1124.0447
}

BOOST_AUTO_TEST_CASE(rows_at_the_delpt_interval) {
  for (double dt : {0.1, 0.25}) {
    BOOST_TEST_CONTEXT("DELPT " << dt) {
      const Flight f = fly(vehicle_text(dt));
      const double tf = f.r.summary.flight_time_s;
      BOOST_REQUIRE(f.r.summary.status == "ok");
      const long k_max = static_cast<long>(std::floor(tf / dt + 1e-9));
      const bool on_grid = std::abs(tf - static_cast<double>(k_max) * dt) < 1e-9;
      const std::size_t expect = static_cast<std::size_t>(1 + k_max + (on_grid ? 0 : 1));
      const auto pts = table_points(*f.sys, f.r);
      BOOST_REQUIRE(pts.size() == expect);
      for (long k = 0; k <= k_max; ++k)  // the sample times are k·DELPT (the grid's own arithmetic)
        BOOST_TEST(std::abs(pts[static_cast<std::size_t>(k)].fp.t - static_cast<double>(k) * dt) < 1e-9);
      BOOST_TEST(pts.back().fp.t == tf);
      // There are event rows (ignition, burnout, apogee, ...) in the trajectory: none is tabulated.
      BOOST_TEST(f.r.rows.size() > pts.size());
      const std::string text = tables_text(*f.sys, f.r, 1, UnitSystem::Metric);
      BOOST_TEST(text.find(std::to_string(expect) + " rows") != std::string::npos);
      BOOST_TEST(parse_tables(text).at(1).size() == expect);
    }
  }
}

BOOST_AUTO_TEST_CASE(mass_properties_and_winds_by_hand) {
  const Flight f = fly(vehicle_text(0.1));
  const auto pts = table_points(*f.sys, f.r);
  const auto t6 = table_values(6, pts.front(), f.v);
  // t = 0: airframe 10 kg at x 0.8 (ixx 0.02), case 2 kg at (x 1.6, r 0.01, phi 90 deg:
  // z_R = 0.01), propellant 3 kg at x 1.5.
  const double m = 15.0, xcg = (10 * 0.8 + 2 * 1.6 + 3 * 1.5) / m, zcg = 2 * 0.01 / m;
  const double ixx = 0.02 + 2 * 0.01 * 0.01 - m * zcg * zcg;  // parallel axis about the cg
  // Tolerances: a few ulps of rounding in the mass model's sums.
  BOOST_TEST(std::abs(t6[1] - m) < 1e-12);
  BOOST_TEST(std::abs(t6[2] - xcg) < 1e-12);
  BOOST_TEST(std::abs(t6[3]) < 1e-12);  // y_R = r cos 90° ≈ 6e-19
  BOOST_TEST(std::abs(t6[4] - zcg) < 1e-12);
  BOOST_TEST(std::abs(t6[5] - ixx) < 1e-12);
  // I-XZ = Σ m x_B z_B about the cg, F_B = (−x_R, y_R, −z_R): the case's offset from the cg.
  const double ixz = 2 * (-(1.6 - xcg)) * (-(0.01 - zcg)) + 10 * (-(0.8 - xcg)) * (-(0 - zcg)) +
                     3 * (-(1.5 - xcg)) * (-(0 - zcg));
  BOOST_TEST(std::abs(t6[9] - ixz) < 1e-12, t6[9] << " vs " << ixz);
  for (const TablePoint& p : pts) {
    const auto t3 = table_values(3, p, f.v), t5 = table_values(5, p, f.v);
    // The constant wind (3, 4, 0) m/s in F_I, and its body components have its length 5 m/s.
    BOOST_TEST(t5[7] == 3.0);
    BOOST_TEST(t5[8] == 4.0);
    BOOST_TEST(t5[9] == 0.0);
    BOOST_TEST(std::abs(std::hypot(t3[8], t3[9], t3[10]) - 5.0) < 1e-12);  // rotation: ulps
  }
}

BOOST_AUTO_TEST_CASE(columns_agree_with_the_trajectory_table) {
  const Flight f = fly(vehicle_text(0.1));
  const auto pts = table_points(*f.sys, f.r);
  const auto& cols = trajectory_columns();
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (cols[i].name == name) return i;
    BOOST_FAIL("no column " << name);
    return std::size_t{0};
  };
  std::size_t k = 0;
  for (const TablePoint& p : pts) {
    while (k < f.r.rows.size() && f.r.rows[k][0] != p.fp.t) ++k;  // the row the point was evaluated from
    BOOST_REQUIRE(k < f.r.rows.size());
    const auto& row = f.r.rows[k];
    const auto t1 = table_values(1, p, f.v), t2 = table_values(2, p, f.v), t3 = table_values(3, p, f.v),
               t6 = table_values(6, p, f.v);
    // The same evaluation of the same state: identical numbers.
    BOOST_TEST(t1[1] == row[col("x")]);
    BOOST_TEST(t1[3] == row[col("height")]);
    BOOST_TEST(t1[4] == row[col("speed")]);
    BOOST_TEST(t1[8] == row[col("aspect_elevation")]);
    BOOST_TEST(t2[1] == row[col("theta")]);
    BOOST_TEST(t2[4] == row[col("p")]);
    BOOST_TEST(t3[3] == row[col("qbar")]);
    BOOST_TEST(t3[4] == row[col("mach")]);
    BOOST_TEST(t6[1] == row[col("mass")]);
    BOOST_TEST(t6[5] == row[col("ixx")]);
  }
}

BOOST_AUTO_TEST_CASE(coupling_moment_from_the_other_tables) {
  // COUP = −ω × (I ω) for F_B with ω from table 2 and I from table 6 (tensor: diagonal I-XX..,
  // off-diagonal −I-XY, −I-XZ, −I-YZ): an independent assembly of the same quantities.
  const Flight f = fly(vehicle_text(0.1));
  const double rad = std::numbers::pi / 180.0;
  for (const TablePoint& p : table_points(*f.sys, f.r)) {
    const auto t2 = table_values(2, p, f.v), t5 = table_values(5, p, f.v), t6 = table_values(6, p, f.v);
    Mat3 I;
    I << t6[5], -t6[8], -t6[9], -t6[8], t6[6], -t6[10], -t6[9], -t6[10], t6[7];
    const Vec3 w(t2[4] * rad, t2[5] * rad, t2[6] * rad);
    const Vec3 c = -w.cross(I * w);
    const double scale = std::max(1e-6, (I * w).norm() * w.norm());
    for (int i = 0; i < 3; ++i)  // Tolerance: deg ↔ rad round trips, 1e-12 of the term's scale.
      BOOST_TEST(std::abs(t5[1 + i] - c[i]) <= 1e-12 * scale, "t " << p.fp.t << " axis " << i);
  }
}

BOOST_AUTO_TEST_CASE(rates_are_derivatives_of_the_tabulated_states) {
  // P-DOT, Q-DOT, R-DOT (F_B) and U-DOT against central differences of P, Q, R and u over
  // ±0.002 s in the coast (after burnout at 1.1 s, before impact). The non-rolling formulation
  // integrates F_B' rates: its F_B rates need the roll of F_B relative to F_B' (σ̇ = p).
  // Canted fins keep the vehicle spinning through the coast (p ≈ 2 V C_lδ δ / (−C_lp b) ≈ 20 rad/s at
  // 200 m/s), so that the F_B' → F_B rotation of the rates matters.
  const std::string spinning = edit(vehicle_text(0.002), "cmq: -500\n", "cmq: -500\n  cl_delta: 1.0\n  fin_cant_deg: 3\n");
  const std::string axisym = edit(spinning, "case_cg: {x_m: 1.6, r_m: 0.01, phi_deg: 90}", "case_cg: {x_m: 1.6}");
  for (const std::string form : {"general", "nonrolling"}) {
    BOOST_TEST_CONTEXT(form) {
      const std::string text =
          form == "general" ? spinning
                            : edit(axisym, "sample_dt_s: ", "formulation: nonrolling, sample_dt_s: ");
      const Flight f = fly(text);
      const auto pts = table_points(*f.sys, f.r);
      const double tf = f.r.summary.flight_time_s;
      std::vector<const TablePoint*> coast;
      for (const auto& p : pts)
        if (p.fp.t > 1.3 && p.fp.t < tf - 1.0) coast.push_back(&p);
      BOOST_REQUIRE(coast.size() > 100u);
      BOOST_TEST(std::abs(table_values(2, *coast.back(), f.v)[4]) > 300.0);  // still spinning [deg/s]
      double scale[4] = {0, 0, 0, 0};
      for (const auto* p : coast) {
        const auto t2 = table_values(2, *p, f.v);
        for (int i = 0; i < 3; ++i) scale[i] = std::max(scale[i], std::abs(t2[7 + i]));
        scale[3] = std::max(scale[3], std::abs(p->udot));
      }
      for (std::size_t k = 1; k + 1 < coast.size(); ++k) {
        const TablePoint &a = *coast[k - 1], &b = *coast[k], &c = *coast[k + 1];
        const double h2 = c.fp.t - a.fp.t;
        if (std::abs(h2 - 0.004) > 1e-9) continue;  // neighbours on the grid only
        const auto ta = table_values(2, a, f.v), tb = table_values(2, b, f.v), tc = table_values(2, c, f.v);
        for (int i = 0; i < 3; ++i) {
          const double fd = (tc[4 + i] - ta[4 + i]) / h2;
          // Tolerance: the central difference's relative error (ω h)²/6 for an oscillation at ω;
          // the fastest here are the pitch oscillation after burnout, ω ≈ 40 rad/s, and the spin,
          // ≈ 20 rad/s (h = 0.002 s: ≤ 0.1 %): 1 % of the largest rate.
          BOOST_TEST(std::abs(fd - tb[7 + i]) <= 0.01 * scale[i] + 1e-9, "t " << b.fp.t << " axis " << i);
        }
        const double fdu = (c.fp.v_B.x() - a.fp.v_B.x()) / h2;
        BOOST_TEST(std::abs(fdu - b.udot) <= 0.01 * scale[3] + 1e-9, "t " << b.fp.t << " u");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(cli_tables_option_and_deck_default) {
  const fs::path d = fs::temp_directory_path() / ("balsim_tables_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "v.yaml") << vehicle_text(0.5);
  // YAML: no tables unless asked; --tables 2 --units imperial.
  BOOST_REQUIRE(run("run '" + (d / "v.yaml").string() + "' -q --output-dir '" + (d / "a").string() + "'",
                    (d / "log").string()) == 0);
  BOOST_TEST(!fs::exists(d / "a" / "tables.txt"));
  BOOST_REQUIRE(run("run '" + (d / "v.yaml").string() + "' -q --tables 2 --units imperial --output-dir '" +
                        (d / "b").string() + "'",
                    (d / "log").string()) == 0);
  const std::string b = slurp(d / "b" / "tables.txt");
  BOOST_TEST(b.find("TABLE 2 ") != std::string::npos);
  BOOST_TEST(b.find("TABLE 3 ") == std::string::npos);
  BOOST_TEST(headers(b, 1).second.at(1) == "(FT)");
  // A deck with NCOUT = 11: table 1, metric (OUTPU: NCONV = 1, NTABL = 1).
  BOOST_REQUIRE(run("run '" + kSrc + "/tests/fixtures/single_stage.dat' -q --output-dir '" + (d / "c").string() + "'",
                    (d / "log").string()) == 0);
  const std::string c = slurp(d / "c" / "tables.txt");
  BOOST_TEST(c.find("TABLE 1 ") != std::string::npos);
  BOOST_TEST(c.find("TABLE 2 ") == std::string::npos);
  BOOST_TEST(headers(c, 1).second.at(1) == "(M)");
  // A bad value is a usage error: exit 2, nothing written.
  BOOST_TEST(run("run '" + (d / "v.yaml").string() + "' --tables 7 --output-dir '" + (d / "e").string() + "'",
                 (d / "log").string()) == 2);
  BOOST_TEST(!fs::exists(d / "e"));
  fs::remove_all(d);
}
