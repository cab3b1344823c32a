// The `balsim` executable as a user runs it: exit statuses, files written (and not written),
// the CSV header with units, the summary JSON.
#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

#include "cli_helpers.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const std::string kBin = BALSIM_BINARY;
const std::string kSrc = BALSIM_SOURCE_DIR;

int run(const std::string& args, const fs::path& log) { return balsim::testing::run_balsim(args, log); }

using balsim::testing::slurp;

fs::path fresh_dir(const std::string& name) { return balsim::testing::fresh_dir("cli", name); }

}  // namespace

BOOST_AUTO_TEST_CASE(help_exits_zero_and_documents_run) {
  const fs::path d = fresh_dir("help");
  fs::create_directories(d);
  BOOST_TEST(run("run --help", (d / "log").string()) == 0);
  const std::string h = slurp(d / "log");
  for (const char* opt : {"--integrator", "--rtol", "--atol", "--dt-burn", "--dt-coast", "--sample-dt", "--output-dir",
                          "--formulation", "--attitude", "--quiet"})
    BOOST_TEST(h.find(opt) != std::string::npos, "help mentions " << opt);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(run_writes_three_files_with_units) {
  const fs::path d = fresh_dir("mk66");
  fs::create_directories(d);
  const int rc = run("run '" + kSrc + "/vehicles/mk66.yaml' --rtol 1e-8 --output-dir '" + (d / "out").string() + "'",
                     (d / "log").string());
  BOOST_REQUIRE_EQUAL(rc, 0);
  const std::string csv = slurp(d / "out" / "trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* col : {"t [s]", "x [m]", "altitude [m]", "speed [m/s]", "alpha [deg]", "mach [-]", "qbar [Pa]",
                          "mass [kg]", "thrust [N]", "drag [N]", "xcg [m]"})
    BOOST_TEST(header.find(col) != std::string::npos, "header has " << col);
  const std::string ev = slurp(d / "out" / "events.csv");
  BOOST_TEST(ev.find("ignition:") != std::string::npos);
  BOOST_TEST(ev.find("burnout:") != std::string::npos);
  BOOST_TEST(ev.find("rail_exit") != std::string::npos);
  BOOST_TEST(ev.find("apogee") != std::string::npos);
  const auto j = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  BOOST_TEST(j["status"] == "ok");
  BOOST_TEST(j["settings"]["rtol"].get<double>() == 1e-8);
  BOOST_TEST(j["solver_statistics"]["steps"].get<long>() > 0);
  // No temporary files are left behind by the atomic writes.
  for (const auto& e : fs::directory_iterator(d / "out"))
    BOOST_TEST(e.path().filename().string().find(".tmp.") == std::string::npos);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(bad_input_exits_2_and_writes_nothing) {
  const fs::path d = fresh_dir("bad");
  fs::create_directories(d);
  const fs::path bad = d / "bad.yaml";
  {
    std::ofstream f(bad);
    f << "name: broken\nlaunch:\n  rail_length_m: 1.0\n  elevation_deg: banana\n";
  }
  const int rc = run("run '" + bad.string() + "' --output-dir '" + (d / "out").string() + "'", (d / "log").string());
  BOOST_TEST(rc == 2);
  BOOST_TEST(!fs::exists(d / "out"));
  const std::string log = slurp(d / "log");
  BOOST_TEST(log.find("bad.yaml:") != std::string::npos, "message names the file: " << log);
  // Unknown option and missing file are bad input too.
  BOOST_TEST(run("run '" + kSrc + "/vehicles/mk66.yaml' --no-such-option", (d / "log2").string()) == 2);
  BOOST_TEST(run("run '" + (d / "missing.yaml").string() + "'", (d / "log3").string()) == 2);
  BOOST_TEST(run("run '" + kSrc + "/vehicles/mk66.yaml' --integrator euler", (d / "log4").string()) == 2);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(solver_failure_exits_3_and_keeps_what_was_computed) {
  // An absurdly tight tolerance with a tiny step budget makes CVODE give up early: the run
  // must say so (exit 3), keep the rows computed so far and name the failure in summary.json.
  const fs::path d = fresh_dir("fail");
  fs::create_directories(d);
  const int rc = run("run '" + kSrc + "/vehicles/mk66.yaml' --rtol 1e-15 --atol 1e-15 --max-steps 50 --output-dir '" +
                         (d / "out").string() + "'",
                     (d / "log").string());
  BOOST_TEST(rc == 3);
  const auto j = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  BOOST_TEST(j["status"] == "solver_failure");
  BOOST_TEST(j["failure"]["reason"].get<std::string>().find("CVode") != std::string::npos);
  BOOST_TEST(j["failure"]["last_good_state"].size() > 10u);
  const std::string csv = slurp(d / "out" / "trajectory.csv");
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') >= 2);  // header + at least the initial row
  BOOST_TEST(slurp(d / "log").find("last good state at t =") != std::string::npos);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(fixed_step_failure_exits_3_and_keeps_rows_and_statistics) {
  // robot9 with RK4 / the legacy loop at (dt_burn, dt_coast) = (0.1, 0.5) s: the spinning body's
  // fast modes make the fixed step unstable and the state leaves the US 1976 range within ~3 s
  // (measured: both fail at t = 3.1 s). A fixed step cannot be retried smaller: the run must end
  // on the last completed step, exit 3, and keep its rows and its step counts.
  for (const std::string integ : {"rk4", "legacy"}) {
    const fs::path d = fresh_dir("fixedfail_" + integ);
    // The legacy loop with robot9's quaternion state (its default is the listing's Euler angles,
    // which happen to survive these steps).
    const std::string att = integ == "legacy" ? " --attitude quaternion" : "";
    const int rc = run("run '" + kSrc + "/vehicles/robot9.yaml' --integrator " + integ + att +
                           " --dt-burn 0.1 --dt-coast 0.5 -q --output-dir '" + (d / "out").string() + "'",
                       (d / "log").string());
    BOOST_TEST(rc == 3, integ);
    const auto j = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
    // A step that leaves a model's range is status "model_range" (docs/models/flight-limits.md);
    // rk4's unstable step overshoots the atmosphere's floor to −5e12 m, where gravity ends it.
    BOOST_TEST(j["status"] == "model_range", integ);
    const std::string reason = j["failure"]["reason"].get<std::string>();
    BOOST_TEST(reason.find(integ + ": the step from t = ") == 0u, reason);
    BOOST_TEST(reason.find("left a model's range: ") != std::string::npos, reason);
    BOOST_TEST(j["solver_statistics"]["steps"].get<long>() > 5, integ);  // the counts are kept
    BOOST_TEST(j["solver_statistics"]["rhs_evals"].get<long>() >= 4 * j["solver_statistics"]["steps"].get<long>());
    // The last row is the "end" row at the failure's last good time, which the summary reports.
    const std::string csv = slurp(d / "out" / "trajectory.csv");
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    BOOST_TEST(last.find(",end") != std::string::npos, last);
    BOOST_TEST(std::stod(last) == j["flight_time_s"].get<double>());
    BOOST_TEST(std::stod(last) == j["failure"]["t_s"].get<double>());
    fs::remove_all(d);
  }
}

BOOST_AUTO_TEST_CASE(deck_runs_directly) {
  const fs::path d = fresh_dir("deck");
  fs::create_directories(d);
  BOOST_TEST(run("run '" + kSrc + "/tests/fixtures/single_stage.dat' -q --output-dir '" + (d / "out").string() + "'",
                 (d / "log").string()) == 0);
  BOOST_TEST(fs::exists(d / "out" / "summary.json"));
  BOOST_TEST(run("run '" + kSrc + "/tests/fixtures/bad_letter.dat' --output-dir '" + (d / "out2").string() + "'",
                 (d / "log2").string()) == 2);
  BOOST_TEST(!fs::exists(d / "out2"));
  fs::remove_all(d);
}
