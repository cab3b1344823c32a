// balsim tests — input problems that used to escape the input-error path (exit 2 with
// file:line:column, key path and expectation): multi-document YAML, values tagged as strings,
// alias chains, many keys and many cases (each must be linear: the tests use sizes at which a
// quadratic or exponential reader would not finish within the ctest timeout), the run limits,
// thrust files, and the 1983 deck's value errors at their card and columns.
#define BOOST_TEST_MODULE input_hardening
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "balsim/error.hpp"
#include "balsim/io/run_limits.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/legacy/deck.hpp"
#include "balsim/sim/cases.hpp"
#include "cli_helpers.hpp"
#include "deck_fixtures.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
using fixture::edit;
using fixture::expect_error;
using fixture::kMinimal;
using fixture::line_of;

namespace {

/// The minimal vehicle with `extra` appended (a `cases:` list, ...).
std::string with(const std::string& extra) { return kMinimal + extra; }

/// The InputError of parsing deck text (fails the test when there is none).
InputError deck_error(const std::string& text) {
  try {
    (void)deck_to_vehicle(parse_deck(text, "deck.dat"));
  } catch (const InputError& e) {
    BOOST_TEST_MESSAGE("message: " << e.what());
    return e;
  }
  BOOST_FAIL("no InputError");
  throw;  // unreachable
}

/// single_stage.dat with columns [col, col+width) of card `card` (1-based) replaced by `text`.
std::string deck_with(int card, int col, const std::string& text) {
  auto lines = testing::lines_of("single_stage.dat");
  std::string& l = lines.at(static_cast<std::size_t>(card - 1));
  if (l.size() < 80) l.resize(80, ' ');
  l.replace(static_cast<std::size_t>(col - 1), text.size(), text);
  std::string s;
  for (const auto& x : lines) s += x + "\n";
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(yaml)

BOOST_AUTO_TEST_CASE(a_second_document_is_rejected) {
  const std::string text = kMinimal + "---\nname: second\n";
  // Located at the '---' that starts the second document.
  expect_error(text, line_of(text, "---"), {"more than one YAML document", "expected one vehicle document"});
}

BOOST_AUTO_TEST_CASE(a_number_tagged_as_string_is_rejected_like_a_quoted_one) {
  const std::string tagged = edit(kMinimal, "mass_kg: 10", "mass_kg: !!str 10");
  expect_error(tagged, line_of(tagged, "!!str"), {"airframe.mass_kg", "(tagged !!str)", "expected a mass"});
  const std::string quoted = edit(kMinimal, "mass_kg: 10", "mass_kg: \"10\"");
  expect_error(quoted, line_of(quoted, "\"10\""), {"airframe.mass_kg", "(quoted)"});
  // An explicit numeric tag is a number: the same vehicle as the plain one.
  const Vehicle plain = parse_vehicle_yaml(kMinimal, "ok.yaml", "");
  const Vehicle f = parse_vehicle_yaml(edit(kMinimal, "mass_kg: 10", "mass_kg: !!float 10"), "ok.yaml", "");
  BOOST_TEST(f.airframe.mass_kg == plain.airframe.mass_kg);
}

BOOST_AUTO_TEST_CASE(an_alias_chain_in_a_case_is_rejected_without_expanding_it) {
  // 30 levels of 10 aliases each: 10^30 leaves when expanded. The error is at the first
  // unknown key of the case; reading it must not walk the expansion.
  std::string c = "cases:\n  - name: deep\n    launch:\n      elevation_deg: 45\n      l0: &l0 [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n";
  for (int i = 1; i < 30; ++i) {
    c += "      l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) c += (j ? ", *l" : "*l") + std::to_string(i - 1);
    c += "]\n";
  }
  const std::string text = with(c);
  try {
    (void)yaml_cases(text, "deep.yaml", "");
    BOOST_ERROR("no InputError");
  } catch (const InputError& e) {
    const std::string m = e.what();
    BOOST_TEST(e.line() == line_of(text, "l0: &l0"));
    BOOST_TEST(m.find("cases[0].launch.l0") != std::string::npos, m);
    BOOST_TEST(m.find("unknown key 'l0'") != std::string::npos, m);
    BOOST_TEST(m.find("(case 'deep')") != std::string::npos, m);
  }
}

BOOST_AUTO_TEST_CASE(a_duplicate_among_100000_keys_is_found_at_its_line) {
  std::string text = kMinimal + "observer:\n";
  for (int i = 0; i < 100000; ++i) text += "  k" + std::to_string(i) + ": 0\n";
  text += "  k5: 1\n";
  expect_error(text, line_of(text, "  k5: 1"), {"observer.k5", "duplicate key"});
}

BOOST_AUTO_TEST_CASE(a_thousand_cases_are_read_with_their_own_overrides) {
  std::string c = "cases:\n";
  for (int i = 0; i < 1000; ++i)
    c += "  - name: c" + std::to_string(i) + "\n    launch: {elevation_deg: " + std::to_string(10 + i % 80) + "}\n";
  const CaseSet set = yaml_cases(with(c), "many.yaml", "");
  BOOST_TEST(set.cases.size() == 1000u);
  BOOST_TEST(set.named);
  for (std::size_t i = 0; i < set.cases.size(); i += 97) {
    BOOST_TEST(set.cases[i].name == "c" + std::to_string(i));
    BOOST_TEST(set.cases[i].vehicle.launch.theta0_rad == deg_to_rad(10.0 + static_cast<double>(i % 80)));
  }
  // A repeated name among them is found at its line.
  const std::string dup = with(c + "  - name: c500\n");
  expect_error(dup, static_cast<int>(std::count(dup.begin(), dup.end(), '\n')), {"cases[1000].name", "given twice"});
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(run_limits)

BOOST_AUTO_TEST_CASE(absurd_simulation_settings_are_located_input_errors) {
  // Each bound of balsim/io/run_limits.hpp, at the key that breaks it.
  const std::string base = edit(kMinimal, "name: minimal\n",
                                "name: minimal\nsimulation:\n  t_stop_s: 100\n  sample_dt_s: 0.1\n"
                                "  dt_burn_s: 0.002\n  dt_coast_s: 0.01\n");
  const std::string rows = edit(base, "sample_dt_s: 0.1", "sample_dt_s: 1e-308");
  expect_error(rows, line_of(rows, "1e-308"), {"simulation.sample_dt_s", "at most 1000000 rows"});
  const std::string t = edit(base, "t_stop_s: 100", "t_stop_s: 1e308");
  expect_error(t, line_of(t, "1e308"), {"simulation.t_stop_s", "at most 1000000 s"});
  const std::string h = edit(base, "dt_burn_s: 0.002", "dt_burn_s: 1e-300");
  expect_error(h, line_of(h, "1e-300"), {"simulation.dt_burn_s", "fixed steps"});
  // Just inside the bounds: accepted (10^6 rows; 10^8 steps).
  const std::string edge = edit(edit(base, "sample_dt_s: 0.1", "sample_dt_s: 0.0001"), "dt_burn_s: 0.002",
                                "dt_burn_s: 0.000001");
  BOOST_CHECK_NO_THROW(parse_vehicle_yaml(edge, "edge.yaml", ""));
}

BOOST_AUTO_TEST_CASE(the_limits_are_the_documented_values) {
  // docs/vehicle-format.md "Run limits" states these numbers.
  BOOST_TEST(kMaxSampleRows == 1e6);
  BOOST_TEST(kMaxFixedSteps == 1e8);
  BOOST_TEST(kMaxTStopS == 1e6);
  SimulationSpec s;
  s.t_stop_s = 10;
  s.sample_dt_s = 1e-5;  // exactly 10^6 rows: allowed
  BOOST_CHECK_NO_THROW(check_run_limits(s));
  s.sample_dt_s = 0.99e-5;
  BOOST_CHECK_THROW(check_run_limits(s), InputError);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(files)

BOOST_AUTO_TEST_CASE(a_thrust_file_name_over_the_system_limit_is_an_input_error) {
  const std::string text = edit(kMinimal, "    thrust:\n      - [0, 0]\n      - [0.1, 5000]\n      - [1.0, 5000]\n      - [1.1, 0]\n",
                                "    thrust_file: " + std::string(300, 'a') + ".eng\n");
  expect_error(text, line_of(text, "thrust_file"), {"motors.m1.thrust_file", "File name too long", "expected a RASP"});
}

BOOST_AUTO_TEST_CASE(an_empty_eng_file_is_named_once) {
  const std::string eng = fixture::write_file("empty.eng", "");
  const std::string text = edit(kMinimal, "    thrust:\n      - [0, 0]\n      - [0.1, 5000]\n      - [1.0, 5000]\n      - [1.1, 0]\n",
                                "    thrust_file: empty.eng\n");
  try {
    (void)parse_vehicle_yaml(text, "v.yaml", fixture::scratch_dir());
    BOOST_ERROR("no InputError");
  } catch (const InputError& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("the file is empty") != std::string::npos, m);
    BOOST_TEST(m.find(eng) == 0u, m);
    BOOST_TEST(m.find(eng, 1) == std::string::npos, "the path is repeated: " << m);
  }
}

BOOST_AUTO_TEST_CASE(a_directory_as_the_vehicle_says_so) {
  for (const std::string& p : {fixture::scratch_dir(), fixture::scratch_dir() + "/dir.dat"}) {
    std::filesystem::create_directories(p);
    try {
      (void)load_cases(p);
      BOOST_ERROR("no InputError for " << p);
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find("is a directory") != std::string::npos, e.what());
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(deck_values)

// Value errors found by validate() on the converted deck: at the deck variable's card and
// columns, as "deck.dat:CARD:COL: VAR: card CARD, columns a-b, deck converted to SI: ...".
// The cards and columns are those of SM 1081 A1.2 (card 2: DEL1 DEL2 TSTOP ALTST DELPT in
// F10.2 fields 1-10, 11-20, ...; card 6 THETO; card 8 B in columns 41-50).
BOOST_AUTO_TEST_CASE(value_errors_name_card_columns_and_variable) {
  const Deck clean = parse_deck(testing::slurp(testing::fixture("single_stage.dat")), "deck.dat");
  struct Case {
    const char* var;
    std::string value;
    const char* expect;
  };
  const Case cases[] = {{"DEL1", "       0.0", "expected a step > 0"},
                        {"DEL2", "       0.0", "expected a step > 0"},
                        {"TSTOP", "       0.0", "expected a time > 0"},
                        {"DELPT", "       0.0", "expected an interval > 0"},
                        {"DELPT", "  1.0E-300", "at most 1000000 rows"},
                        {"THETO", "      91.0", "within [-90, 90] deg"},
                        {"B", "       0.0", "expected a diameter > 0"},
                        {"SREF", "       0.0", "expected an area > 0"},
                        {"WTAPE", "      -1.0", "expected a mass > 0"},
                        {"XIXTP", "       0.0", "expected a moment of inertia > 0"},
                        {"SPIMP(1)", "       0.0", "expected a specific impulse > 0"},
                        {"CTHR(1)", "       0.0", "expected a factor > 0"},
                        {"AMACH(2)", "       0.0", "strictly increasing mach"},
                        {"TTHRT(2,1)", "       0.0", "strictly increasing time"}};
  for (const Case& c : cases) {
    const DeckLocation at = clean.location(c.var);
    BOOST_TEST_CONTEXT(c.var << " = " << c.value) {
      const InputError e = deck_error(deck_with(at.card, at.column, c.value));
      const std::string m = e.what();
      BOOST_TEST(e.line() == at.card);
      BOOST_TEST(e.column() == at.column);
      BOOST_TEST(e.key() == c.var);
      const std::string where = "deck.dat:" + std::to_string(at.card) + ":" + std::to_string(at.column) + ": " + c.var +
                                ": card " + std::to_string(at.card) + ", columns " + std::to_string(at.column) + "-" +
                                std::to_string(at.column + 9) + ", deck converted to SI: ";
      BOOST_TEST(m.rfind(where, 0) == 0u, m);
      BOOST_TEST(m.find(c.expect) != std::string::npos, m);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
