// What a new user trips over, tested through the `balsim` executable as a user runs it: the
// progress line (terminal only), the run budget that stops a diverging flight, sanity warnings
// and the static margin, time-limited results marked as such, option range messages, the
// `did you mean` for abbreviations, file modes, a stale tables.txt, the meteorological wind form.
#define BOOST_TEST_MODULE cli_polish
#include <boost/test/unit_test.hpp>

#include "cli_helpers.hpp"

#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "vehicle_yaml_fixture.hpp"

namespace fs = std::filesystem;
using balsim::testing::fresh_dir;
using balsim::testing::slurp;
using fixture::edit;
using fixture::kMinimal;

namespace {

const std::string kSrc = BALSIM_SOURCE_DIR;
const std::string kBin = BALSIM_BINARY;

int run(const std::string& args, const fs::path& log) { return balsim::testing::run_balsim(args, log); }

/// Runs `balsim ARGS` on a pseudo-terminal (util-linux `script`), so that stderr is a tty;
/// the terminal's output (stdout and stderr) goes to `log`. Returns the exit status.
int run_on_terminal(const std::string& args, const fs::path& log) {
  std::string cmd;
  cmd.append("script -qec \"'").append(kBin).append("' ").append(args).append("\" /dev/null >'").append(log.string());
  cmd.append("' 2>&1");
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

nlohmann::json summary(const fs::path& dir) { return nlohmann::json::parse(slurp(dir / "summary.json")); }

/// The last "WHAT: k/n" of a progress line in `text` as {k, n}; {-1, -1} when there is none.
std::pair<long, long> last_progress(const std::string& text, const std::string& what) {
  const std::regex re(what + ": ([0-9]+)/([0-9]+)");
  std::pair<long, long> last{-1, -1};
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    last = {std::stol((*it)[1]), std::stol((*it)[2])};
  return last;
}

/// robot9 with its damping coefficients' sign flipped and made large: a flight that spins up
/// without end (its steps shrink until the run budget stops it).
std::string diverging_robot9(const fs::path& dir) {
  std::string t = slurp(kSrc + "/vehicles/robot9.yaml");
  t = edit(t, "cmq: -90", "cmq: 900");
  t = edit(t, "cnr: -92", "cnr: 900");
  t = edit(t, "thrust_file: ", "thrust_file: " + kSrc + "/vehicles/");
  const fs::path p = dir / "diverging.yaml";
  std::ofstream(p) << t;
  return p.string();
}

std::string write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

}  // namespace

BOOST_AUTO_TEST_CASE(progress_line_on_a_terminal_and_silent_otherwise) {
  const fs::path d = fresh_dir("polish", "progress");
  const std::string sweep = kSrc + "/vehicles/mk66_elevation_sweep.yaml";  // 4 cases
  BOOST_REQUIRE_EQUAL(run_on_terminal("run '" + sweep + "' --output-dir '" + (d / "a").string() + "'", d / "tty.log"), 0);
  const std::string tty = slurp(d / "tty.log");
  BOOST_TEST((last_progress(tty, "run") == std::pair<long, long>{4, 4}), tty);
  BOOST_REQUIRE_EQUAL(run("run '" + sweep + "' --output-dir '" + (d / "b").string() + "'", d / "pipe.log"), 0);
  const std::string pipe = slurp(d / "pipe.log");
  BOOST_TEST(last_progress(pipe, "run").first == -1, pipe);
  BOOST_TEST(pipe.find('\r') == std::string::npos);
  // -q on a terminal: nothing.
  BOOST_REQUIRE_EQUAL(run_on_terminal("run '" + sweep + "' -q --output-dir '" + (d / "c").string() + "'", d / "q.log"), 0);
  BOOST_TEST(slurp(d / "q.log").empty(), slurp(d / "q.log"));

  // converge, envelope, montecarlo: the count reaches the total announced (the total is exact).
  const std::string mk66 = kSrc + "/vehicles/mk66.yaml", mc = kSrc + "/vehicles/mk66_dispersion.yaml";
  BOOST_REQUIRE_EQUAL(run_on_terminal("converge '" + mk66 + "' --quick --methods rk4,cvode --no-plots --output-dir '" +
                                          (d / "cv").string() + "'",
                                      d / "cv.log"),
                      0);
  const auto cv = last_progress(slurp(d / "cv.log"), "converge");
  BOOST_TEST(cv.first > 2);
  BOOST_TEST(cv.first == cv.second, slurp(d / "cv.log"));
  BOOST_REQUIRE_EQUAL(
      run_on_terminal("envelope '" + mc + "' --no-plots --output-dir '" + (d / "env").string() + "'", d / "env.log"), 0);
  const auto env = last_progress(slurp(d / "env.log"), "envelope");
  BOOST_TEST(env.first > 5);
  BOOST_TEST(env.first == env.second, slurp(d / "env.log"));
  BOOST_REQUIRE_EQUAL(run_on_terminal("montecarlo '" + mc + "' -n 6 -j 1 --no-plots --output-dir '" +
                                          (d / "mc").string() + "'",
                                      d / "mc.log"),
                      0);
  BOOST_TEST((last_progress(slurp(d / "mc.log"), "montecarlo") == std::pair<long, long>{6, 6}), slurp(d / "mc.log"));
}

BOOST_AUTO_TEST_CASE(a_diverging_run_is_stopped_by_the_step_budget_with_what_was_computed) {
  const fs::path d = fresh_dir("polish", "budget");
  const std::string v = diverging_robot9(d);
  // 100 000 steps: the flight reaches them within 5 s of flight time (it needs 2.8 million steps
  // for the first 6 s); a normal robot9 flight takes about 11 000 steps in all.
  const int rc = run("run '" + v + "' --step-budget 100000 --output-dir '" + (d / "out").string() + "'", d / "log");
  const std::string log = slurp(d / "log");
  BOOST_TEST(rc == 3, log);
  BOOST_TEST(log.find("step budget") != std::string::npos, log);
  BOOST_TEST(log.find("--step-budget") != std::string::npos, log);
  // The wrong-sign damping was reported at load time, naming the keys.
  BOOST_TEST(log.find("warning: " + v + ": aerodynamics.cmq: 900 is positive") != std::string::npos, log);
  BOOST_TEST(log.find("aerodynamics.cnr") != std::string::npos, log);
  const auto j = summary(d / "out");
  BOOST_TEST(j["status"] == "run_limit");
  BOOST_TEST(log.find("100000 integration steps") != std::string::npos, log);
  BOOST_TEST(j["solver_statistics"]["steps"].get<long>() <= 100000);
  BOOST_TEST(j["failure"]["t_s"].get<double>() > 0.0);
  BOOST_TEST(j["failure"]["t_s"].get<double>() < 6.0);
  BOOST_TEST(!j["warnings"].empty());
  BOOST_TEST(fs::file_size(d / "out" / "trajectory.csv") > 1000u);  // the rows up to the stop are kept
}

BOOST_AUTO_TEST_CASE(the_event_row_limit_stops_a_run) {
  const fs::path d = fresh_dir("polish", "events");
  const std::string v = kSrc + "/vehicles/robot9.yaml";  // 26 events in a normal flight
  const int rc = run("run '" + v + "' --event-rows 5 --output-dir '" + (d / "out").string() + "'", d / "log");
  BOOST_TEST(rc == 3, slurp(d / "log"));
  const auto j = summary(d / "out");
  BOOST_TEST(j["status"] == "run_limit");
  BOOST_TEST(j["message"].get<std::string>().find("event-row limit") != std::string::npos);
  // The check follows each step: the step that reached 5 may have recorded a few at once.
  std::ifstream ev(d / "out" / "events.csv");
  long lines = 0;
  for (std::string l; std::getline(ev, l);) ++lines;
  BOOST_TEST(lines - 1 >= 5);
  BOOST_TEST(lines - 1 <= 10);
}

BOOST_AUTO_TEST_CASE(sanity_warnings_and_the_static_margin) {
  const fs::path d = fresh_dir("polish", "margin");
  // kMinimal: airframe 10 kg at x 0.8 m, case 2 kg at 1.6 m, propellant 3 kg at 1.5 m, b = 0.1 m.
  // x_cg loaded = (8 + 3.2 + 4.5)/15 m; x_cp at M = 0 is 1.5 m. At M = 2 x_cp is set to 1.0 m:
  // ahead of the loaded cg (1.0467 m) but behind the empty one ((8 + 3.2)/12 = 0.9333 m).
  // The rail holds it until the thrust (0 N at t = 0) beats gravity.
  const std::string text = edit(edit(kMinimal, "[2.0, 0.6, 9.0, 1.6]", "[2.0, 0.6, 9.0, 1.0]"), "elevation_deg: 45",
                                "elevation_deg: 45\n  rail_length_m: 1");
  const std::string v = write(d, "v.yaml", text);
  BOOST_REQUIRE_EQUAL(run("run '" + v + "' --output-dir '" + (d / "out").string() + "'", d / "log"), 0);
  const std::string log = slurp(d / "log");
  const auto w = log.find("aerodynamics.mach_table: the centre of pressure is ahead of the centre of gravity");
  BOOST_REQUIRE_MESSAGE(w != std::string::npos, log);
  const std::string line = log.substr(w, log.find('\n', w) - w);
  BOOST_TEST(line.find("loaded (launch)") != std::string::npos, line);
  BOOST_TEST(line.find("at M = 2:") != std::string::npos, line);
  BOOST_TEST(line.find("-0.467 calibres") != std::string::npos, line);  // (1.0 − 15.7/15)/0.1
  BOOST_TEST(log.find("burnt out") == std::string::npos, log);
  BOOST_TEST(log.find("is positive") == std::string::npos, log);  // clp, cmq of kMinimal are negative

  const auto j = summary(d / "out");
  // Launch: t = 0, M = 0, full propellant. 1e-12 cal: the mass model's weighted sums round off.
  BOOST_TEST(std::abs(j["static_margin_launch_cal"].get<double>() - (1.5 - 15.7 / 15.0) / 0.1) < 1e-12);
  // Burnout: the propellant left is 3 kg less the impulse 5000 N s over Isp·g0 (the mass flow is
  // thrust/(Isp g0)); x_cp at the burnout Mach on the table's line from 1.5 m (M 0) to 1.0 m (M 2).
  const double m_left = 3.0 - 5000.0 / (220.0 * 9.80665);
  const double xcg = (8.0 + 3.2 + 1.5 * m_left) / (12.0 + m_left);
  const double mach = j["stages"][0]["burnout_mach"].get<double>();
  const double xcp = 1.5 - 0.25 * mach;
  // 1e-6 cal: the propellant integrated by CVODE at rtol 1e-10 against the closed-form impulse.
  BOOST_TEST(std::abs(j["stages"][0]["burnout_static_margin_cal"].get<double>() - (xcp - xcg) / 0.1) < 1e-6);
  BOOST_TEST(j["warnings"][0].get<std::string>().find("centre of pressure") != std::string::npos);
  BOOST_TEST(log.find("static margin") != std::string::npos, log);

  // Damping of the wrong sign.
  const std::string pos = write(d, "pos.yaml", edit(kMinimal, "clp: -10", "clp: 10"));
  BOOST_REQUIRE_EQUAL(run("run '" + pos + "' -q --t-stop 0.5 --output-dir '" + (d / "pos").string() + "'", d / "pos.log"), 0);
  BOOST_TEST(slurp(d / "pos.log").find("aerodynamics.clp: 10 is positive") != std::string::npos, slurp(d / "pos.log"));

  // Atmosphere deviations: row 1 is inside ±50 %, row 2 (−60 % pressure) is not and is named; a
  // file whose rows all lie within ±50 % gets no such warning.
  const auto dev_run = [&](const std::string& name, const std::string& rows) {
    const std::string f = write(d, name + ".yaml", kMinimal + "\nenvironment:\n  atmosphere_deviations: " + rows + "\n");
    BOOST_REQUIRE_EQUAL(run("run '" + f + "' -q --t-stop 0.2 --output-dir '" + (d / name).string() + "'", d / (name + ".log")), 0);
    return slurp(d / (name + ".log"));
  };
  const std::string bad = dev_run("dev", "[[0, 10, -5], [5000, 0, -60]]");
  BOOST_TEST(bad.find("environment.atmosphere_deviations: row 2 (altitude 5000 m) deviates by 0 % in temperature and "
                      "-60 % in pressure") != std::string::npos, bad);
  const std::string fine = dev_run("dev_ok", "[[0, 50, -50], [5000, -50, 50]]");
  BOOST_TEST(fine.find("atmosphere_deviations") == std::string::npos, fine);
}

BOOST_AUTO_TEST_CASE(a_time_limited_run_says_apogee_and_impact_were_not_reached) {
  const fs::path d = fresh_dir("polish", "tlimit");
  const std::string v = write(d, "v.yaml", edit(kMinimal, "elevation_deg: 45", "elevation_deg: 45\n  rail_length_m: 1"));
  BOOST_REQUIRE_EQUAL(run("run '" + v + "' --t-stop 2 --output-dir '" + (d / "short").string() + "'", d / "s.log"), 0);
  const std::string s = slurp(d / "s.log");
  BOOST_TEST(s.find("impact           NOT REACHED") != std::string::npos, s);
  BOOST_TEST(s.find("apogee           NOT REACHED") != std::string::npos, s);
  auto j = summary(d / "short");
  BOOST_TEST(j["status"] == "time_limit");
  BOOST_TEST(!j["apogee_reached"].get<bool>());
  BOOST_TEST(!j["impact_reached"].get<bool>());
  BOOST_REQUIRE_EQUAL(run("run '" + v + "' --output-dir '" + (d / "full").string() + "'", d / "f.log"), 0);
  BOOST_TEST(slurp(d / "f.log").find("NOT REACHED") == std::string::npos, slurp(d / "f.log"));
  j = summary(d / "full");
  BOOST_TEST(j["status"] == "ok");
  BOOST_TEST(j["apogee_reached"].get<bool>());
  BOOST_TEST(j["impact_reached"].get<bool>());
}

BOOST_AUTO_TEST_CASE(option_range_errors_say_the_rule) {
  const fs::path d = fresh_dir("polish", "ranges");
  const std::string v = kSrc + "/vehicles/mk66.yaml";
  const struct { std::string args, message; } cases[] = {
      {"--rtol 0", "--rtol: must be > 0 and at most 0.1 (got 0)"},
      {"--t-stop -1", "--t-stop: must be > 0 (got -1)"},
      {"--max-steps 0", "--max-steps: must be between 1 and 1000000000 (got 0)"},
      {"--tables 9", "--tables: must be between 0 and 6 (got 9)"}};
  for (const auto& c : cases) {
    BOOST_TEST(run("run '" + v + "' " + c.args + " --output-dir '" + (d / "o").string() + "'", d / "log") == 2);
    const std::string log = slurp(d / "log");
    BOOST_TEST(log.find(c.message) != std::string::npos, log);
    BOOST_TEST(log.size() < 200u, log);  // no 300-digit bound
    BOOST_TEST(!fs::exists(d / "o"));
  }
}

BOOST_AUTO_TEST_CASE(did_you_mean_knows_abbreviations) {
  const fs::path d = fresh_dir("polish", "dym");
  const std::string v = write(d, "v.yaml", edit(kMinimal, "[mach, cd, cn_alpha, xcp_m]", "[mach, cd, cna, xcp_m]"));
  BOOST_TEST(run("run '" + v + "' --output-dir '" + (d / "o").string() + "'", d / "log") == 2);
  BOOST_TEST(slurp(d / "log").find("unknown column 'cna' (did you mean 'cn_alpha'?)") != std::string::npos,
             slurp(d / "log"));
}

BOOST_AUTO_TEST_CASE(output_files_are_0644_and_a_stale_tables_txt_goes) {
  const fs::path d = fresh_dir("polish", "files");
  const std::string v = kSrc + "/vehicles/mk66.yaml";
  const fs::path out = d / "out";
  const std::string cmd = "umask 022; '" + kBin + "' run '" + v + "' -q --output-dir '" + out.string() + "'";
  BOOST_REQUIRE_EQUAL(std::system((cmd + " --tables 2").c_str()), 0);
  BOOST_REQUIRE(fs::exists(out / "tables.txt"));
  for (const char* f : {"trajectory.csv", "events.csv", "summary.json", "cases.csv", "tables.txt"}) {
    struct stat st {};
    BOOST_REQUIRE(::stat((out / f).c_str(), &st) == 0);
    BOOST_TEST((st.st_mode & 07777) == 0644u, f);
  }
  BOOST_REQUIRE_EQUAL(std::system(cmd.c_str()), 0);  // the same directory, without --tables
  BOOST_TEST(!fs::exists(out / "tables.txt"));
  BOOST_TEST(fs::exists(out / "summary.json"));
}

BOOST_AUTO_TEST_CASE(wind_from_is_the_meteorological_form_of_wind) {
  const fs::path d = fresh_dir("polish", "windfrom");
  const std::string base = edit(kMinimal, "elevation_deg: 45", "elevation_deg: 45\n  rail_length_m: 1");
  // A 10 m/s wind from 180° (blowing from −x_I toward +x_I) is W = (10, 0, 0); one from 90°
  // (from +y_I) is W = (0, −10, 0).
  const struct { const char* from; const char* w; } pairs[] = {{"[[0, 180, 10]]", "[[0, 10, 0, 0]]"},
                                                              {"[[0, 90, 10]]", "[[0, 0, -10, 0]]"}};
  for (const auto& p : pairs) {
    const std::string a = write(d, "a.yaml", base + "environment: {wind_from: " + p.from + "}\n");
    const std::string b = write(d, "b.yaml", base + "environment: {wind: " + p.w + "}\n");
    BOOST_REQUIRE_EQUAL(run("run '" + a + "' -q --output-dir '" + (d / "a").string() + "'", d / "a.log"), 0);
    BOOST_REQUIRE_EQUAL(run("run '" + b + "' -q --output-dir '" + (d / "b").string() + "'", d / "b.log"), 0);
    const auto ja = summary(d / "a"), jb = summary(d / "b");
    // cos(π/2), sin(π) are 6e-17 and 1.2e-16, not 0: a 1e-15 m/s wind component. Its own effect
    // is ~1e-13 m, but CVODE's adaptive step sequence (rtol 1e-10) follows such a perturbation
    // by up to its integration error (≤ 2e-4 m, README; measured 1.2e-6 m here): 1e-4 m, still
    // 4 orders below what a wrong wind direction moves (metres).
    for (const char* k : {"range_m", "cross_range_m", "apogee_m"})
      BOOST_TEST(std::abs(ja[k].get<double>() - jb[k].get<double>()) < 1e-4, p.from << " " << k);
    BOOST_TEST(std::abs(jb["cross_range_m"].get<double>()) + std::abs(jb["range_m"].get<double>()) > 1.0);
  }
  const std::string both = write(d, "c.yaml", base + "environment: {wind: [[0, 1, 0, 0]], wind_from: [[0, 1, 1]]}\n");
  BOOST_TEST(run("run '" + both + "' --output-dir '" + (d / "c").string() + "'", d / "c.log") == 2);
  BOOST_TEST(slurp(d / "c.log").find("environment.wind_from") != std::string::npos, slurp(d / "c.log"));
}
