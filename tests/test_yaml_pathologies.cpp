// YAML texts that once made the reader hang or grow without bound, and the seed corpus of
// the vehicle-file fuzz target. Each must end, promptly, in a located InputError (exit 2) or
// a vehicle. "Promptly" is held by this test's ctest TIMEOUT (tests/CMakeLists.txt: 30 s for
// the whole file, where each text below took from 40 s to forever before its fix); the
// assertions check the outcome.
#define BOOST_TEST_MODULE yaml_pathologies
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "cli_helpers.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(BALSIM_SOURCE_DIR) / "fuzz" / "corpus" / "yaml";

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The InputError of reading `text` as a vehicle file with its cases (fails the test when
/// there is none).
InputError error_of(const std::string& text) {
  try {
    VehicleFile base;
    (void)parse_vehicle_cases(text, "t.yaml", "", base);
  } catch (const InputError& e) {
    BOOST_TEST_MESSAGE("message: " << e.what());
    return e;
  }
  BOOST_FAIL("no InputError");
  throw;  // unreachable
}

void expect(const std::string& text, int line, int column, const std::string& part) {
  const InputError e = error_of(text);
  BOOST_TEST(e.file() == "t.yaml");
  BOOST_TEST(e.line() == line);
  BOOST_TEST(e.column() == column);
  BOOST_TEST(std::string(e.what()).find(part) != std::string::npos, e.what());
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_fuzz_finding_with_a_stray_comma_is_exit_2_at_its_line) {
  // A mutation of robot9.yaml whose second line, a comment's continuation, starts with ','.
  // yaml-cpp 0.7's LoadAll never consumed that token and appended empty documents until memory
  // ran out (> 60 s, gigabytes); now one document is read and the comma is the error.
  const fs::path file = kCorpus / "stray_comma_document.yaml";
  BOOST_REQUIRE(fs::exists(file));
  const std::string text = read(file);
  BOOST_REQUIRE(text.find("\n,1Introduction") != std::string::npos);  // line 2 starts with ','
  const auto dir = testing::fresh_dir("yaml_pathologies", "cli");
  const fs::path out = dir / "out";
  const int rc = testing::run_balsim("run '" + file.string() + "' -q --output-dir '" + out.string() + "'",
                                     dir / "log.txt");
  const std::string log = testing::slurp(dir / "log.txt");
  BOOST_TEST(rc == 2, log);
  BOOST_TEST(log.find("stray_comma_document.yaml:2:1: YAML syntax error: unexpected ','") != std::string::npos, log);
  BOOST_TEST(!fs::exists(out));  // exit 2 writes nothing
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(every_seed_of_the_fuzz_corpus_is_read_or_rejected) {
  int files = 0;
  for (const auto& f : fs::directory_iterator(kCorpus)) {
    ++files;
    BOOST_TEST_CONTEXT(f.path().filename().string()) {
      try {
        VehicleFile base;
        // Thrust files are not there (the fuzz target reads nothing but its input either).
        (void)parse_vehicle_cases(read(f.path()), f.path().string(), "/nonexistent-balsim-test", base);
      } catch (const InputError& e) {
        BOOST_TEST(std::string(e.what()).find(f.path().string()) == 0u, e.what());  // located in the file
      }
    }
  }
  BOOST_TEST(files >= 5);  // minimal, minimal_cases, mk66 sweep, robot9, stray comma
}

BOOST_AUTO_TEST_CASE(tokens_that_cannot_start_a_node_are_located) {
  expect(",", 1, 1, "unexpected ','");
  expect("name: x\n,\n", 2, 1, "end of map not found");  // inside a mapping yaml-cpp says so itself
  expect("[1]\n,\n", 2, 1, "unexpected ','");            // after a complete document
  expect("]\n", 1, 1, "YAML syntax error");
  expect("}\n", 1, 1, "YAML syntax error");
}

BOOST_AUTO_TEST_CASE(second_documents_are_refused_at_their_start) {
  const std::string a = fixture::kMinimal + "---\nname: b\n";
  expect(a, fixture::line_of(a, "---"), 1, "more than one YAML document");  // at its '---'
  const std::string b = fixture::kMinimal + "...\nname: b\n";  // implicit second document
  expect(b, fixture::line_of(b, "name: b"), 1, "more than one YAML document");
  // A document end marker alone ends the one document: the vehicle is read.
  VehicleFile base;
  BOOST_TEST(parse_vehicle_cases(fixture::kMinimal + "...\n", "t.yaml", "", base).empty());  // no cases
  BOOST_TEST(base.vehicle.name == "minimal");
}

BOOST_AUTO_TEST_CASE(deep_nesting_is_a_syntax_error_not_a_stack_overflow) {
  // 10,000 open brackets: yaml-cpp's depth guard stops at 2,000 levels.
  const std::string deep = "name: " + std::string(10000, '[');
  const InputError e = error_of(deep);
  BOOST_TEST(e.line() == 1);
  BOOST_TEST(std::string(e.what()).find("YAML syntax error") != std::string::npos, e.what());
}

