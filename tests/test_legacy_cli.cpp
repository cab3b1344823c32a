// balsim — `balsim import-deck`, deck → YAML → run equivalence, `--integrator legacy` and
// `balsim compare`, through the executable (BALSIM_BINARY) and the library.
#define BOOST_TEST_MODULE legacy_cli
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

#include <nlohmann/json.hpp>

#include "balsim/legacy/deck.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/legacy/legacy_compare.hpp"
#include "balsim/sim/simulation.hpp"

namespace fs = std::filesystem;
using namespace balsim;

namespace {

const std::string kBin = BALSIM_BINARY;
const std::string kSrc = BALSIM_SOURCE_DIR;
const std::string kFix = kSrc + "/tests/fixtures/";

int run(const std::string& args, const fs::path& log) { return balsim::testing::run_balsim(args, log); }

using balsim::testing::slurp;

fs::path fresh_dir(const std::string& name) { return balsim::testing::fresh_dir("legacy", name); }

std::string q(const fs::path& p) {
  std::string s(1, '\'');  // (built up: GCC 12 warns falsely on "'" + string + "'")
  s += p.string();
  s += '\'';
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(import_deck_writes_a_loadable_yaml_with_provenance) {
  const fs::path d = fresh_dir("import");
  for (const char* deck : {"single_stage.dat", "multi_motor.dat", "wind_atmos.dat"}) {
    const fs::path out = d / (std::string(deck) + ".yaml");
    BOOST_TEST(run("import-deck " + q(kFix + deck) + " -o " + q(out), d / "log") == 0, deck << ": " << slurp(d / "log"));
    const std::string y = slurp(out);
    BOOST_TEST(y.rfind("# Imported from the BALSIM", 0) == 0);
    // The file reads back as the same vehicle the deck converts to.
    const Vehicle a = deck_to_vehicle(read_deck(kFix + deck));
    const Vehicle b = load_vehicle_yaml(out.string());
    BOOST_TEST(b.name == a.name);
    BOOST_TEST(b.stages.size() == a.stages.size());
    BOOST_TEST(b.motor_types.at(0).thrust.y == a.motor_types.at(0).thrust.y);
    BOOST_TEST(b.launch.theta0_rad == a.launch.theta0_rad);
  }
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(import_deck_bad_deck_exits_2_and_writes_nothing) {
  const fs::path d = fresh_dir("import_bad");
  for (const char* deck : {"bad_missing_card.dat", "bad_letter.dat", "bad_count_max.dat", "bad_ntype.dat"}) {
    const fs::path out = d / "vehicle.yaml";
    BOOST_TEST(run("import-deck " + q(kFix + deck) + " -o " + q(out), d / "log") == 2, deck);
    const std::string log = slurp(d / "log");
    BOOST_TEST(log.find("card") != std::string::npos, deck << ": " << log);  // the reader's message
    BOOST_TEST(log.find(deck) != std::string::npos, deck << ": " << log);
    BOOST_TEST(!fs::exists(out), deck);
    // An existing file is left as it was.
    { std::ofstream(out) << "previous\n"; }
    BOOST_TEST(run("import-deck " + q(kFix + deck) + " -o " + q(out), d / "log") == 2);
    BOOST_TEST(slurp(out) == "previous\n");
    fs::remove(out);
  }
  BOOST_TEST(run("import-deck " + q(kFix + "single_stage.dat"), d / "log") == 2);  // -o is required
  BOOST_TEST(run("import-deck " + q(d / "no_such.dat") + " -o " + q(d / "x.yaml"), d / "log") == 2);
  BOOST_TEST(!fs::exists(d / "x.yaml"));
  fs::remove_all(d);
}

// `balsim run DECK` and `balsim run (import-deck DECK)` fly the same vehicle: identical rows.
BOOST_AUTO_TEST_CASE(deck_and_imported_yaml_fly_identically) {
  const fs::path d = fresh_dir("roundtrip");
  const std::string deck = kFix + "single_stage.dat";
  BOOST_REQUIRE(run("import-deck " + q(deck) + " -o " + q(d / "v.yaml"), d / "log") == 0);
  for (const char* integ : {"legacy", "rk4"}) {
    const std::string opts = std::string(" --integrator ") + integ + " -q --output-dir ";
    BOOST_REQUIRE(run("run " + q(deck) + opts + q(d / "deck"), d / "log") == 0);
    BOOST_REQUIRE(run("run " + q(d / "v.yaml") + opts + q(d / "yaml"), d / "log") == 0);
    const std::string a = slurp(d / "deck" / "trajectory.csv"), b = slurp(d / "yaml" / "trajectory.csv");
    BOOST_TEST(a.size() > 10000u);
    BOOST_TEST(a == b, integ);
    const auto ja = nlohmann::json::parse(slurp(d / "deck" / "summary.json"));
    const auto jb = nlohmann::json::parse(slurp(d / "yaml" / "summary.json"));
    BOOST_TEST(ja["range_m"].get<double>() == jb["range_m"].get<double>());
    BOOST_TEST(ja["integrator"] == integ);
  }
  // Through the library with the reference integrator as well.
  const Vehicle vd = deck_to_vehicle(read_deck(deck));
  const Vehicle vy = load_vehicle_yaml((d / "v.yaml").string());
  RunOptions o;
  const FlightResult rd = simulate(SixDof(vd), o), ry = simulate(SixDof(vy), o);
  BOOST_TEST(rd.rows == ry.rows);
  fs::remove_all(d);
}

// The legacy summary holds the listing's own values: range_m is RANGE = the final XI, i.e.
// the x of the appended last row (not balsim's located termination).
BOOST_AUTO_TEST_CASE(legacy_summary_is_the_listings) {
  const fs::path d = fresh_dir("summary");
  BOOST_REQUIRE(run("run " + q(kFix + "single_stage.dat") + " --integrator legacy -q --output-dir " + q(d), d / "log") ==
                0);
  const auto j = nlohmann::json::parse(slurp(d / "summary.json"));
  std::istringstream csv(slurp(d / "trajectory.csv"));
  std::string line, last;
  std::getline(csv, line);  // header: t [s],x [m],…
  while (std::getline(csv, line)) last = line;
  const double x_last = std::stod(last.substr(last.find(',') + 1));
  BOOST_TEST(j["range_m"].get<double>() == x_last);  // XIO = 0 in this deck
  BOOST_TEST(j["settings"]["integrator"] == "legacy");
  BOOST_TEST(j.contains("legacy_note"));
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(compare_attribution_adds_up) {
  const SixDof sys(deck_to_vehicle(read_deck(kFix + "single_stage.dat")));
  const LegacyComparison c = compare_legacy(sys, CompareOptions{});
  const CompareRun& ref = c.run("reference");
  const CompareRun& lg = c.run("legacy");
  BOOST_TEST(c.attribution.size() == 6u);
  for (std::size_t k = 0; k < kQuantityCount; ++k) {
    double sum = 0.0;
    for (const auto& t : c.attribution) sum += t.value[k];
    const double total = lg.q[k] - ref.q[k];
    // A telescoping sum of 6 differences of O(|Q|) numbers: rounding only.
    BOOST_TEST(std::abs(sum - total) <= 1e-12 * std::abs(ref.q[k]) + 1e-15, compare_quantities()[k].key);
  }
  // This deck has TCCD = 0.8: the plume-drag pass pattern (an O(1) effect, ~0.9 on average)
  // is most of the legacy range error; the stage-time pattern is the next largest.
  const auto& a1 = c.attribution[0].value[kRange];
  BOOST_TEST(std::abs(a1) > 0.8 * std::abs(lg.q[kRange] - ref.q[kRange]));
  BOOST_TEST(std::abs(lg.q[kRange] - ref.q[kRange]) > 10.0);  // measured 31.6 m
  BOOST_TEST(lg.max_dr_m > 10 * c.run("classic_unaligned").max_dr_m);
  BOOST_TEST(!c.deviations.empty());
}

BOOST_AUTO_TEST_CASE(compare_command_writes_json_and_csv) {
  const fs::path d = fresh_dir("compare");
  BOOST_TEST(run("compare " + q(kFix + "single_stage.dat") + " --no-plot -q --output-dir " + q(d), d / "log") == 0,
             slurp(d / "log"));
  const auto j = nlohmann::json::parse(slurp(d / "compare.json"));
  BOOST_TEST(j["runs"].contains("legacy"));
  BOOST_TEST(j["attribution"]["range_m"].contains("c_end_of_shot_test"));
  BOOST_TEST(slurp(d / "compare.csv").rfind("t [s],legacy dx [m]", 0) == 0);
  BOOST_TEST(!fs::exists(d / "compare.png"));  // --no-plot
  BOOST_TEST(run("compare " + q(kFix + "bad_letter.dat") + " --no-plot --output-dir " + q(d / "bad"), d / "log") == 2);
  BOOST_TEST(!fs::exists(d / "bad"));
  fs::remove_all(d);
}
