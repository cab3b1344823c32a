// Multi-case runs (include/balsim/sim/cases.hpp, docs/vehicle-format.md "cases"): the override
// semantics of a YAML `cases:` list, errors located at the case's line, the INPUS elevation
// sweep of a deck with NFIN = 3, and the OUTAB summary table (cases.csv) against the per-case
// summaries written by `balsim run`.
#define BOOST_TEST_MODULE cases
#include <boost/test/unit_test.hpp>

#include "cli_helpers.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/cases.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
namespace fs = std::filesystem;
using fixture::edit;
using fixture::kMinimal;
using fixture::line_of;

namespace {

const std::string kSrc = BALSIM_SOURCE_DIR;
const std::string kBin = BALSIM_BINARY;

/// kMinimal with a `cases:` list appended.
std::string with_cases(const std::string& cases) { return kMinimal + "cases:\n" + cases; }

/// Case `i` of `text`, read as "c.yaml".
Vehicle case_vehicle(const std::string& text, std::size_t i) {
  return parse_vehicle_case(text, "c.yaml", fixture::scratch_dir(), i);
}

/// The same file written by hand (the override applied to the text): what a case must equal.
Vehicle by_hand(const std::string& text) { return parse_vehicle_yaml(text, "c.yaml", fixture::scratch_dir()); }

/// Checks that applying case `i` throws an InputError at `line` whose message has every part.
void expect_case_error(const std::string& text, std::size_t i, int line, std::initializer_list<std::string> parts) {
  try {
    case_vehicle(text, i);
    BOOST_ERROR("no InputError; expected one at line " << line);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_MESSAGE("message: " << msg);
    BOOST_TEST(e.file() == "c.yaml");
    BOOST_TEST(e.line() == line, "line " << e.line() << " != " << line << " in: " << msg);
    BOOST_TEST(msg.find("c.yaml:" + std::to_string(line) + ":") == 0, msg);
    for (const auto& p : parts) BOOST_TEST(msg.find(p) != std::string::npos, "'" << msg << "' lacks '" << p << "'");
  }
}

int run(const std::string& args, const fs::path& log) { return balsim::testing::run_balsim(args, log); }

using balsim::testing::slurp;

fs::path fresh_dir(const std::string& name) { return balsim::testing::fresh_dir("cases", name); }

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) { out.push_back(cur); cur.clear(); } else { cur += c; }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

}  // namespace

// ---- override semantics ------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(scalar_override_is_a_deep_merge) {
  // Only launch.elevation_deg changes; the other launch keys (p_dps) and sections stay.
  const std::string text = with_cases("  - name: steep\n    launch: {elevation_deg: 60}\n");
  const Vehicle v = case_vehicle(text, 0);
  fixture::same_vehicle(v, by_hand(edit(kMinimal, "elevation_deg: 45", "elevation_deg: 60")));
  BOOST_TEST(v.launch.theta0_rad == deg_to_rad(60.0));
  BOOST_TEST(v.launch.p0_radps == deg_to_rad(360.0));  // kept from the base's launch mapping
}

BOOST_AUTO_TEST_CASE(a_case_without_overrides_is_the_base_file) {
  const std::string text = with_cases("  - name: base\n  - name: other\n    launch: {elevation_deg: 50}\n");
  fixture::same_vehicle(case_vehicle(text, 0), by_hand(kMinimal));
  BOOST_TEST(case_vehicle(text, 1).launch.theta0_rad == deg_to_rad(50.0));
}

BOOST_AUTO_TEST_CASE(lists_and_tables_are_replaced_whole) {
  // mach_table.rows: 3 rows replace the base's 2 (columns, a sibling key, are inherited);
  // stages: the one stage replaces the base's, so its case_cg r_m/phi_deg go back to 0.
  const std::string text = with_cases(
      "  - name: new tables\n"
      "    aerodynamics:\n"
      "      mach_table:\n"
      "        rows: [[0.0, 0.4, 10.0, 1.5], [1.0, 0.45, 9.5, 1.55], [2.0, 0.5, 9.0, 1.6]]\n"
      "    stages:\n"
      "      - motor: m1\n"
      "        ignition_time_s: 0.5\n"
      "        thrust_point: {x_m: 2.0}\n"
      "        case_cg: {x_m: 1.6}\n"
      "        propellant_cg: {x_m: 1.5}\n");
  const Vehicle v = case_vehicle(text, 0);
  std::string hand = edit(kMinimal, "      - [0.0, 0.5, 10.0, 1.5]\n      - [2.0, 0.6, 9.0, 1.6]\n",
                          "      - [0.0, 0.4, 10.0, 1.5]\n      - [1.0, 0.45, 9.5, 1.55]\n      - [2.0, 0.5, 9.0, 1.6]\n");
  hand = edit(hand, "ignition_time_s: 0\n", "ignition_time_s: 0.5\n");
  hand = edit(hand, "case_cg: {x_m: 1.6, r_m: 0.01, phi_deg: 90}", "case_cg: {x_m: 1.6}");
  fixture::same_vehicle(v, by_hand(hand));
  BOOST_TEST(v.aero.mach.size() == 3u);
  BOOST_TEST(v.stages.at(0).case_cg.r_m == 0.0);
}

BOOST_AUTO_TEST_CASE(map_form_motors_merge_per_motor_and_new_sections_are_added) {
  // motors.m1.isp_s changes, m1's thrust table stays; the base has no environment section.
  const std::string text = with_cases(
      "  - name: windy\n"
      "    motors: {m1: {isp_s: 250}}\n"
      "    environment:\n"
      "      wind: [[0, 1, 2, 0], [1000, 3, 4, 0]]\n");
  const Vehicle v = case_vehicle(text, 0);
  const std::string hand = edit(kMinimal, "isp_s: 220", "isp_s: 250") +
                           "environment:\n  wind: [[0, 1, 2, 0], [1000, 3, 4, 0]]\n";
  fixture::same_vehicle(v, by_hand(hand));
  BOOST_TEST(v.motor_types.at(0).isp_s == 250.0);
  BOOST_TEST(v.motor_types.at(0).thrust.x.size() == 4u);
  BOOST_TEST(v.wind.w2_mps == (std::vector<double>{2.0, 4.0}));
}

BOOST_AUTO_TEST_CASE(yaml_cases_names_origins_and_no_cases) {
  const std::string text = with_cases("  - name: a\n  - name: b\n    launch: {elevation_deg: 30}\n");
  const CaseSet set = yaml_cases(text, "c.yaml", fixture::scratch_dir());
  BOOST_TEST(set.named);
  BOOST_TEST(!set.deck_ncout.has_value());
  BOOST_REQUIRE(set.cases.size() == 2u);
  BOOST_TEST(set.cases[0].name == "a");
  BOOST_TEST(set.cases[1].name == "b");
  BOOST_TEST(set.cases[1].origin.find("cases[1], line " + std::to_string(line_of(text, "  - name: b"))) !=
             std::string::npos, set.cases[1].origin);
  // No `cases:`: the base is the one unnamed case, named after the vehicle.
  const CaseSet one = yaml_cases(kMinimal, "c.yaml", fixture::scratch_dir());
  BOOST_TEST(!one.named);
  BOOST_REQUIRE(one.cases.size() == 1u);
  BOOST_TEST(one.cases[0].name == "minimal");
  fixture::same_vehicle(one.cases[0].vehicle, by_hand(kMinimal));
}

// ---- errors in a case ----------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(an_error_in_a_case_points_at_its_line) {
  const std::string text = with_cases(
      "  - name: good\n"
      "    launch: {elevation_deg: 50}\n"
      "  - name: typo\n"
      "    launch: {elevaton_deg: 50}\n"
      "  - name: range\n"
      "    launch:\n"
      "      elevation_deg: 145\n");
  BOOST_CHECK_NO_THROW(case_vehicle(text, 0));
  expect_case_error(text, 1, line_of(text, "{elevaton_deg"),
                    {"cases[1].launch.elevaton_deg", "did you mean 'elevation_deg'", "case 'typo'"});
  expect_case_error(text, 2, line_of(text, "elevation_deg: 145"),
                    {"cases[2].launch.elevation_deg", "[-90, 90]", "case 'range'"});
}

BOOST_AUTO_TEST_CASE(case_level_keys_are_checked) {
  const std::string text = with_cases(
      "  - name: a\n    lanch: {elevation_deg: 50}\n"
      "  - name: b\n    format_version: 1\n"
      "  - name: c\n    launch:\n"
      "  - name: ../escape\n");
  expect_case_error(text, 0, line_of(text, "lanch"), {"cases[0].lanch", "did you mean 'launch'"});
  expect_case_error(text, 1, line_of(text, "    format_version"), {"cases[1].format_version", "cannot be given in a case"});
  expect_case_error(text, 2, line_of(text, "    launch:\n  - name: ../"), {"cases[2].launch", "has no value"});
  expect_case_error(text, 3, line_of(text, "../escape"), {"cases[3].name", "directory name"});
}

BOOST_AUTO_TEST_CASE(a_base_key_in_conflict_with_a_case_names_the_case) {
  // The case adds a fifth column; the base's rows (not overridden) have four values. The error
  // is located at the base's row, keeps its own key path, and names the case and its line.
  const std::string text = with_cases(
      "  - name: wide\n    aerodynamics:\n      mach_table: {columns: [mach, cd, cn_alpha, xcp_m, cn_beta]}\n");
  expect_case_error(text, 0, line_of(text, "- [0.0, 0.5, 10.0, 1.5]"),
                    {"aerodynamics.mach_table.rows[0]", "expected a row of 5 numbers",
                     "with the overrides of case 'wide', cases[0] at line " + std::to_string(line_of(text, "- name: wide"))});
  try {
    case_vehicle(text, 0);
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("cases[0].aerodynamics") == std::string::npos, e.what());
  }
}

// ---- decks: INPUS ----------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(inpus_sets_45_to_70_degrees_then_keeps_the_last) {
  const double expect[] = {45, 50, 55, 60, 65, 70, 70, 70};
  double prev = 12.5;  // a deck's THETO: replaced by shot 1
  for (int shot = 1; shot <= 8; ++shot) {
    prev = inpus_elevation_deg(shot, prev);
    BOOST_TEST(prev == expect[shot - 1], "shot " << shot);
  }
}

BOOST_AUTO_TEST_CASE(deck_with_nfin_3_gives_three_inpus_cases) {
  const Deck deck = read_deck(kSrc + "/tests/fixtures/wind_atmos.dat");
  BOOST_REQUIRE(deck.nfin == 3);
  BOOST_TEST(deck.theto == 15.0);  // the punched value, which INPUS overrides
  const CaseSet set = deck_cases(deck);
  BOOST_TEST(set.named);
  BOOST_TEST(set.deck_ncout.value() == -1);
  BOOST_REQUIRE(set.cases.size() == 3u);
  for (int k = 0; k < 3; ++k) {
    const RunCase& c = set.cases[static_cast<std::size_t>(k)];
    BOOST_TEST(c.name == "case" + std::to_string(k + 1));
    const double theto = 45.0 + 5.0 * k;
    // Tolerance: the deck converter's deg → rad may round differently from deg_to_rad by an ulp.
    BOOST_TEST(std::abs(c.vehicle.launch.theta0_rad - deg_to_rad(theto)) <= 1e-15);
    // Nothing but THETO differs from the deck as punched.
    Vehicle v = deck_to_vehicle(deck);
    v.launch.theta0_rad = c.vehicle.launch.theta0_rad;
    fixture::same_vehicle(c.vehicle, v);
  }
}

BOOST_AUTO_TEST_CASE(deck_with_nfin_1_flies_as_punched) {
  const Deck deck = read_deck(kSrc + "/tests/fixtures/single_stage.dat");
  BOOST_REQUIRE(deck.nfin == 1);
  const CaseSet set = deck_cases(deck);
  BOOST_TEST(!set.named);
  BOOST_REQUIRE(set.cases.size() == 1u);
  fixture::same_vehicle(set.cases[0].vehicle, deck_to_vehicle(deck));
}

BOOST_AUTO_TEST_CASE(ncout_decoding_follows_outpu) {
  // NCONV = NCOUT/10 > 0 → metric; NTABL = NCOUT − 10·NCONV tables (at most 6); NCOUT < 0 → none.
  BOOST_TEST(ncout_tables(11) == 1);
  BOOST_TEST((ncout_units(11) == UnitSystem::Metric));
  BOOST_TEST(ncout_tables(16) == 6);
  BOOST_TEST(ncout_tables(19) == 6);
  BOOST_TEST(ncout_tables(3) == 3);
  BOOST_TEST((ncout_units(3) == UnitSystem::Imperial));
  BOOST_TEST(ncout_tables(10) == 0);
  BOOST_TEST((ncout_units(10) == UnitSystem::Metric));
  BOOST_TEST(ncout_tables(-1) == 0);
  BOOST_TEST((ncout_units(-1) == UnitSystem::Imperial));
}

// ---- the summary table ----------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(outab_text_converts_to_imperial) {
  CaseOutcome c;
  c.name = "x";
  c.summary.status = "ok";
  c.summary.range_m = 3048.0;            // = 10000 ft exactly
  c.summary.apogee_m = 304.8;            // = 1000 ft
  c.summary.flight_time_s = 12.5;
  c.summary.apogee_time_s = 6.25;
  c.summary.max_mach = 1.5;
  c.summary.max_qbar_pa = 47.880258980335843 * 200.0;  // 200 lbf/ft² (1 lbf/ft² = 4.4482216152605/0.3048² Pa)
  const auto imp = lines_of(outab_text({c}, UnitSystem::Imperial));
  BOOST_REQUIRE(imp.size() == 4u);
  BOOST_TEST(imp[2].find("(FT)") != std::string::npos);
  BOOST_TEST(imp[2].find("(LB/FT2)") != std::string::npos);
  BOOST_TEST(words(imp[3]) == (std::vector<std::string>{"x", "10000.0", "1000.0", "12.500", "6.250", "1.5000", "200.0", "0.0", "10000.0", "ok"}),
             imp[3]);
  const auto met = lines_of(outab_text({c}, UnitSystem::Metric));
  BOOST_TEST(met[2].find("(M)") != std::string::npos);
  BOOST_TEST(met[2].find("(N/M2)") != std::string::npos);
  BOOST_TEST(words(met[3]) == (std::vector<std::string>{"x", "3048.0", "304.8", "12.500", "6.250", "1.5000", "9576.1", "0.0", "3048.0", "ok"}),
             met[3]);
}

BOOST_AUTO_TEST_CASE(cli_cases_csv_equals_the_per_case_summaries) {
  const fs::path d = fresh_dir("csv");
  // The rail holds the vehicle until its thrust (0 N at t0) beats gravity (without one it sinks
  // below the launch height at once and termination ends the flight at t0).
  const std::string text = edit(edit(kMinimal, "elevation_deg: 45", "elevation_deg: 45\n  rail_length_m: 1"),
                                "name: minimal\n", "name: minimal\nsimulation: {t_stop_s: 60}\n") +
                           "cases:\n"
                           "  - name: low\n    launch: {elevation_deg: 30}\n"
                           "  - name: high\n    launch: {elevation_deg: 70}\n";
  std::ofstream(d / "v.yaml") << text;
  const int rc = run("run '" + (d / "v.yaml").string() + "' --output-dir '" + (d / "out").string() + "'",
                     (d / "log").string());
  BOOST_REQUIRE_MESSAGE(rc == 0, slurp(d / "log"));
  const auto csv = lines_of(slurp(d / "out" / "cases.csv"));
  BOOST_REQUIRE(csv.size() == 3u);
  BOOST_TEST(csv[0] == "case,status,range [m],apogee [m],flight_time [s],apogee_time [s],max_mach [-],max_qbar [Pa],"
                       "cross_range [m],ground_range [m]");
  const std::string log = slurp(d / "log");
  const char* names[] = {"low", "high"};
  std::vector<double> ranges;
  for (int i = 0; i < 2; ++i) {
    const auto f = split(csv[static_cast<std::size_t>(i) + 1], ',');
    BOOST_REQUIRE(f.size() == 10u);
    BOOST_TEST(f[0] == names[i]);
    const auto j = nlohmann::json::parse(slurp(d / "out" / names[i] / "summary.json"));
    BOOST_TEST(j.at("case") == names[i]);
    BOOST_TEST(f[1] == j.at("status").get<std::string>());
    // Both are printed with round-trip precision: the same doubles, compared exactly.
    const char* keys[] = {"range_m",  "apogee_m",    "flight_time_s", "apogee_time_s",
                          "max_mach", "max_qbar_pa", "cross_range_m", "ground_range_m"};
    for (int k = 0; k < 8; ++k)
      BOOST_TEST(std::stod(f[static_cast<std::size_t>(k) + 2]) == j.at(keys[k]).get<double>(), names[i] << " " << keys[k]);
    ranges.push_back(j.at("range_m").get<double>());
    BOOST_TEST(fs::exists(d / "out" / names[i] / "trajectory.csv"));
    BOOST_TEST(fs::exists(d / "out" / names[i] / "events.csv"));
    // The printed OUTAB row: the same numbers, rounded as the table prints them (metric default).
    const std::string row = fmt::format("{:.1f} {:.1f} {:.3f} {:.3f} {:.4f} {:.1f} {:.1f} {:.1f} {}",
                                        j.at("range_m").get<double>(), j.at("apogee_m").get<double>(),
                                        j.at("flight_time_s").get<double>(), j.at("apogee_time_s").get<double>(),
                                        j.at("max_mach").get<double>(), j.at("max_qbar_pa").get<double>(),
                                        j.at("cross_range_m").get<double>(), j.at("ground_range_m").get<double>(),
                                        j.at("status").get<std::string>());
    bool found = false;
    for (const auto& l : lines_of(log)) {
      const auto w = words(l);
      if (w.size() == 10 && w[0] == names[i]) {
        std::string rest;
        for (std::size_t k = 1; k < w.size(); ++k) rest += (k > 1 ? " " : "") + w[k];
        BOOST_TEST(rest == row);
        found = true;
      }
    }
    BOOST_TEST(found, "no OUTAB row for " << names[i] << " in:\n" << log);
  }
  BOOST_TEST(ranges[0] != ranges[1]);  // the cases really differ
  BOOST_TEST(log.find("SUMMARY TABLE") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(cli_bad_case_writes_nothing) {
  // The error is in the LAST case: every case is checked before the first one flies.
  const fs::path d = fresh_dir("bad");
  const std::string text = with_cases("  - name: ok\n  - name: bad\n    launch: {elevation_deg: 95}\n");
  std::ofstream(d / "v.yaml") << text;
  const int rc = run("run '" + (d / "v.yaml").string() + "' --output-dir '" + (d / "out").string() + "'",
                     (d / "log").string());
  BOOST_TEST(rc == 2);
  BOOST_TEST(!fs::exists(d / "out"));
  const std::string log = slurp(d / "log");
  BOOST_TEST(log.find("v.yaml:" + std::to_string(line_of(text, "elevation_deg: 95")) + ":") != std::string::npos, log);
  BOOST_TEST(log.find("cases[1].launch.elevation_deg") != std::string::npos, log);
}

BOOST_AUTO_TEST_CASE(cli_deck_nfin_3_runs_three_cases_at_the_inpus_elevations) {
  const fs::path d = fresh_dir("deck");
  const int rc = run("run '" + kSrc + "/tests/fixtures/wind_atmos.dat' --output-dir '" + (d / "out").string() + "'",
                     (d / "log").string());
  BOOST_REQUIRE_MESSAGE(rc == 0, slurp(d / "log"));
  const auto csv = lines_of(slurp(d / "out" / "cases.csv"));
  BOOST_REQUIRE(csv.size() == 4u);
  for (int k = 1; k <= 3; ++k) {
    const std::string name = "case" + std::to_string(k);
    BOOST_TEST(split(csv[static_cast<std::size_t>(k)], ',')[0] == name);
    // The first trajectory row's theta column is the INPUS elevation (the rocket sits on the rail).
    const auto traj = lines_of(slurp(d / "out" / name / "trajectory.csv"));
    BOOST_REQUIRE(traj.size() > 2u);
    const auto head = split(traj[0], ',');
    std::size_t i_theta = 0;
    while (i_theta < head.size() && head[i_theta] != "theta [deg]") ++i_theta;
    BOOST_REQUIRE(i_theta < head.size());
    const double theta0 = std::stod(split(traj[1], ',')[i_theta]);
    // Tolerance: deg → rad → quaternion → Euler angles → deg, a few ulps.
    BOOST_TEST(std::abs(theta0 - (45.0 + 5.0 * (k - 1))) < 1e-9, name << " theta0 " << theta0);
  }
  // NCOUT = −1: no tables, imperial summary.
  BOOST_TEST(!fs::exists(d / "out" / "case1" / "tables.txt"));
  BOOST_TEST(slurp(d / "log").find("imperial units") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(shipped_elevation_sweep_has_its_documented_cases) {
  const CaseSet set = load_cases(kSrc + "/vehicles/mk66_elevation_sweep.yaml");
  BOOST_TEST(set.named);
  BOOST_REQUIRE(set.cases.size() == 4u);
  const char* names[] = {"quadrant-30", "quadrant-45", "quadrant-60", "quadrant-45-crosswind"};
  const double elev[] = {30, 45, 60, 45};
  for (std::size_t i = 0; i < 4; ++i) {
    BOOST_TEST(set.cases[i].name == names[i]);
    BOOST_TEST(set.cases[i].vehicle.launch.theta0_rad == deg_to_rad(elev[i]));
  }
  // The first case overrides nothing: it is the base file, which is vehicles/mk66.yaml plus cases.
  Vehicle mk66 = load_vehicle_yaml(kSrc + "/vehicles/mk66.yaml");
  fixture::same_vehicle(set.cases[0].vehicle, mk66);
  BOOST_TEST(set.cases[0].vehicle.wind.alt_m.empty());
  BOOST_TEST(set.cases[3].vehicle.wind.w2_mps == (std::vector<double>{5.0, 15.0}));
}
