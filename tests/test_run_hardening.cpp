// balsim tests — `balsim run` and `balsim import-deck` on input that used to escape the
// input-error path: every case ends with exit 2, a message with the location, and no file
// written; a non-finite result is never exit 0.
#define BOOST_TEST_MODULE run_hardening
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using balsim::testing::fresh_dir;
using balsim::testing::run_balsim;
using balsim::testing::slurp;

namespace {

const std::string kSrc = BALSIM_SOURCE_DIR;

/// vehicles/mk66.yaml with `from` replaced by `to`, written into `dir` (with the thrust data
/// reachable as vehicles/ has it).
fs::path mk66_with(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string s = slurp(kSrc + "/vehicles/mk66.yaml");
  const auto at = s.find(from);
  BOOST_REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  fs::create_symlink(kSrc + "/vehicles/data", dir / "data");
  const fs::path p = dir / "v.yaml";
  std::ofstream(p) << s;
  return p;
}

/// 1-based line of `needle` in file `p`.
int line_in(const fs::path& p, const std::string& needle) {
  const std::string s = slurp(p);
  const auto at = s.find(needle);
  BOOST_REQUIRE(at != std::string::npos);
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += s[i] == '\n';
  return line;
}

bool nothing_written(const fs::path& out) { return !fs::exists(out); }

}  // namespace

BOOST_AUTO_TEST_CASE(a_launch_state_outside_a_model_is_exit_2_at_the_launch_key) {
  for (const std::string alt : {"1000000", "-6000", "1e300"}) {
    BOOST_TEST_CONTEXT("altitude_m " << alt) {
      const fs::path d = fresh_dir("runhard", "alt");
      const fs::path v = mk66_with(d, "  altitude_m: 0", "  altitude_m: " + alt);
      const int rc = run_balsim("run '" + v.string() + "' -q --output-dir '" + (d / "out").string() + "'", d / "log");
      const std::string log = slurp(d / "log");
      BOOST_TEST(rc == 2, log);
      // The physics may name launch.altitude_m itself; either way the location is in launch.
      const std::string at_launch = v.string() + ":" + std::to_string(line_in(v, "launch:")) + ":";
      const std::string at_alt = v.string() + ":" + std::to_string(line_in(v, "  altitude_m:")) + ":";
      BOOST_TEST((log.find(at_launch) != std::string::npos || log.find(at_alt) != std::string::npos), log);
      BOOST_TEST(log.find("outside") != std::string::npos, log);
      BOOST_TEST(nothing_written(d / "out"));
    }
  }
}

BOOST_AUTO_TEST_CASE(absurd_command_line_values_are_exit_2_and_write_nothing) {
  const std::string v = kSrc + "/vehicles/mk66.yaml";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"--sample-dt 1e-7", "--sample-dt: got 1e-07 s"},
      {"--t-stop 1e308", "--t-stop: got 1e+308 s"},
      {"--integrator rk4 --dt-burn 1e-300", "--dt-burn: got 1e-300 s"},
      {"--integrator legacy --dt-coast 1e-300", "--dt-coast: got 1e-300 s"},
      {"--integrator legacy --dt-burn 1e-300", "--dt-burn: got 1e-300 s"},
      {"--max-steps 99999999999999999999", "--max-steps"},
      {"--rtol 1e300", "--rtol"},
      {"--atol 1e300", "--atol"},
  };
  for (const Case& c : cases) {
    BOOST_TEST_CONTEXT(c.args) {
      const fs::path d = fresh_dir("runhard", "cli");
      const int rc = run_balsim("run '" + v + "' -q " + c.args + " --output-dir '" + (d / "out").string() + "'", d / "log");
      const std::string log = slurp(d / "log");
      BOOST_TEST(rc == 2, log);
      BOOST_TEST(log.find(c.expect) != std::string::npos, log);
      BOOST_TEST(nothing_written(d / "out"));
    }
  }
}

BOOST_AUTO_TEST_CASE(a_deck_delpt_of_1e_300_is_exit_2_at_its_card) {
  const fs::path d = fresh_dir("runhard", "delpt");
  std::string deck = slurp(kSrc + "/tests/fixtures/single_stage.dat");
  const auto eol = deck.find('\n');
  const auto card2 = eol + 1;  // card 2: DEL1 DEL2 TSTOP ALTST DELPT, F10.2 each; DELPT in columns 41-50
  deck.replace(card2 + 40, 10, "  1.0E-300");
  std::ofstream(d / "x.dat") << deck;
  const int rc = run_balsim("run '" + (d / "x.dat").string() + "' -q --output-dir '" + (d / "out").string() + "'", d / "log");
  const std::string log = slurp(d / "log");
  BOOST_TEST(rc == 2, log);
  BOOST_TEST(log.find((d / "x.dat").string() + ":2:41: DELPT: card 2, columns 41-50") != std::string::npos, log);
  BOOST_TEST(nothing_written(d / "out"));
}

BOOST_AUTO_TEST_CASE(a_wind_of_1e308_is_never_exit_0) {
  const fs::path d = fresh_dir("runhard", "wind");
  const fs::path v = mk66_with(d, "  gravity: inverse_square\n",
                               "  gravity: inverse_square\n  wind: [[0, 1e308, 0, 0], [10000, 1e308, 0, 0]]\n");
  const int rc = run_balsim("run '" + v.string() + "' -q --output-dir '" + (d / "out").string() + "'", d / "log");
  BOOST_TEST(rc == 3, slurp(d / "log"));  // a solver failure (exit 3) with what was computed
  const std::string summary = slurp(d / "out" / "summary.json");
  BOOST_TEST(summary.find("\"status\": \"solver_failure\"") != std::string::npos, summary);
}

BOOST_AUTO_TEST_CASE(a_pressure_deviation_of_1e308_percent_is_the_files_error) {
  // p = p_std·(1 + 1e306) is infinite from the launch on: the air itself is not finite, which
  // the deviation row explains — an input error (exit 2) naming it, its line, and no output
  // (docs/models/flight-limits.md), not a solver failure at t = 0.
  const fs::path d = fresh_dir("runhard", "dp");
  const fs::path v = mk66_with(d, "  gravity: inverse_square\n",
                               "  gravity: inverse_square\n  atmosphere_deviations: [[0, 0, 1e308]]\n");
  const int rc = run_balsim("run '" + v.string() + "' -q --output-dir '" + (d / "out").string() + "'", d / "log");
  const std::string log = slurp(d / "log");
  BOOST_TEST(rc == 2, log);
  BOOST_TEST(log.find(v.string() + ":") != std::string::npos, log);
  BOOST_TEST(log.find("environment.atmosphere_deviations: the air at the launch altitude (0 m) is not finite") !=
                 std::string::npos, log);
  BOOST_TEST(nothing_written(d / "out"));
}

BOOST_AUTO_TEST_CASE(a_damping_coefficient_of_1e308_ends_in_flight_as_model_range) {
  // cmq = 1e308 overflows the pitch-damping moment as soon as the vehicle pitches: a model
  // error in flight. CVODE Adams's corrector gives up by itself on it (CV_CONV_FAILURE), which
  // the driver reports as the model's range left (status model_range), not a solver failure.
  const fs::path d = fresh_dir("runhard", "cmq");
  const fs::path v = mk66_with(d, "  cmq: -1060", "  cmq: 1e308");
  const int rc = run_balsim("run '" + v.string() + "' -q --output-dir '" + (d / "out").string() + "'", d / "log");
  const std::string log = slurp(d / "log");
  BOOST_TEST(rc == 3, log);
  BOOST_TEST(log.find("out of model range: cvode: the step from t = ") != std::string::npos, log);
  BOOST_TEST(log.find("aerodynamics") != std::string::npos, log);
  const std::string summary = slurp(d / "out" / "summary.json");
  BOOST_TEST(summary.find("\"status\": \"model_range\"") != std::string::npos, summary);
  BOOST_TEST(summary.find("\"max_mach\": null") == std::string::npos, summary);
  BOOST_TEST(summary.find("\"max_qbar_pa\": null") == std::string::npos, summary);
  // The trajectory up to the failure is kept: the initial row and the rows before it.
  const std::string csv = slurp(d / "out" / "trajectory.csv");
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') >= 3, csv);
}

BOOST_AUTO_TEST_CASE(import_deck_refuses_to_overwrite_its_input) {
  const fs::path d = fresh_dir("runhard", "import");
  fs::copy_file(kSrc + "/tests/fixtures/single_stage.dat", d / "X.dat");
  const std::string before = slurp(d / "X.dat");
  const int rc = run_balsim("import-deck '" + (d / "X.dat").string() + "' -o '" + (d / "X.dat").string() + "'", d / "log");
  BOOST_TEST(rc == 2, slurp(d / "log"));
  BOOST_TEST(slurp(d / "log").find("is the deck being imported") != std::string::npos);
  BOOST_TEST(slurp(d / "X.dat") == before);
}

BOOST_AUTO_TEST_CASE(a_directory_as_the_vehicle_is_exit_2) {
  const fs::path d = fresh_dir("runhard", "dir");
  const int rc = run_balsim("run '" + (kSrc + "/vehicles") + "' -q --output-dir '" + (d / "out").string() + "'", d / "log");
  BOOST_TEST(rc == 2);
  BOOST_TEST(slurp(d / "log").find("is a directory") != std::string::npos, slurp(d / "log"));
  BOOST_TEST(nothing_written(d / "out"));
}

BOOST_AUTO_TEST_CASE(converge_and_compare_apply_the_run_limits_to_their_options) {
  const fs::path d = fresh_dir("runhard", "study");
  int rc = run_balsim("converge '" + kSrc + "/vehicles/mk66.yaml' --sample-dt 1e-9 --output-dir '" +
                          (d / "cv").string() + "'", d / "log");
  BOOST_TEST(rc == 2, slurp(d / "log"));
  BOOST_TEST(slurp(d / "log").find("--sample-dt: got 1e-09 s") != std::string::npos, slurp(d / "log"));
  BOOST_TEST(nothing_written(d / "cv"));
  rc = run_balsim("compare '" + kSrc + "/tests/fixtures/single_stage.dat' --dt-burn 1e-300 --output-dir '" +
                      (d / "cp").string() + "'", d / "log");
  BOOST_TEST(rc == 2, slurp(d / "log"));
  BOOST_TEST(slurp(d / "log").find("--dt-burn: got 1e-300 s") != std::string::npos, slurp(d / "log"));
  BOOST_TEST(nothing_written(d / "cp"));
}
