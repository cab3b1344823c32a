// A dispersion sample allocates nothing after the first (docs/dispersion.md, "How a sample is
// drawn and applied"): global operator new is replaced here by a counting one (tests/counting_new.hpp), and for the
// robot9, mk66 and crv7_bats dispersion specs (plus robot9 with failure modes in most samples,
// so that early burnouts and no-ignitions are drawn and undone) a whole sample as the Monte Carlo
// runner's worker makes it — draw_sample + apply_draw into a SampleWorkspace, the flight
// (FlightEngine::fly into a kept Outcome, the study's default ERK settings) and
// format_sample_line — must make no allocation at all for samples 1..N-1. Each in-place vehicle
// must equal the by-value path's fresh copy of the nominal with the same draw applied, on every
// field a draw changes, and each line must equal the one samples.csv has always had (formatted
// here independently, as "{:.17g}" per number and the reason quoted).
#define BOOST_TEST_MODULE sample_allocations
#include <boost/test/unit_test.hpp>

#include <fmt/format.h>

#include <cstdlib>
#include <new>

#include "counting_new.hpp"

#include "balsim/error.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/montecarlo.hpp"

using namespace balsim;
using namespace balsim::studies;
using balsim::testing::allocations_in;

namespace {
const std::string kVehicles = std::string(BALSIM_SOURCE_DIR) + "/vehicles/";
constexpr std::uint64_t kSamples = 24;  // enough for every failure mode to be drawn and undone (below)

/// samples.csv's line as it was formatted before the workspace: a fresh string per number.
std::string reference_line(std::uint64_t i, const Draw& d, const Outcome& o) {
  std::string line = std::to_string(i) + "," + o.status;
  for (double v : d.values) line += fmt::format(",{:.17g}", v);
  for (double v : outcome_values(o)) line += fmt::format(",{:.17g}", v);
  std::string q;
  for (char c : o.reason) q += c == '"' ? std::string("\"\"") : c == '\n' || c == '\r' ? std::string(" ") : std::string(1, c);
  return line + ",\"" + q + "\"";
}

/// Every field a draw of `s` changes is the same in a and b (exact: the same doubles).
void same_drawn_fields(const DispersionSpec& s, const Vehicle& a, const Vehicle& b) {
  for (const auto& p : s.parameters) {
    const auto acc = compile_parameter(b, p.path);  // by path, not through the spec's accessor
    BOOST_TEST_REQUIRE(acc.has_value());
    BOOST_TEST(get_parameter(a, p.path) == acc->get(b), p.path);
  }
  BOOST_TEST(a.wind.w1_mps == b.wind.w1_mps, boost::test_tools::per_element());
  BOOST_TEST(a.wind.w2_mps == b.wind.w2_mps, boost::test_tools::per_element());
  BOOST_TEST(a.wind.w3_mps == b.wind.w3_mps, boost::test_tools::per_element());
  BOOST_TEST(a.atmosphere.dev_alt_m == b.atmosphere.dev_alt_m, boost::test_tools::per_element());
  BOOST_TEST(a.atmosphere.dev_temperature_pct == b.atmosphere.dev_temperature_pct, boost::test_tools::per_element());
  BOOST_TEST(a.atmosphere.dev_pressure_pct == b.atmosphere.dev_pressure_pct, boost::test_tools::per_element());
  BOOST_TEST_REQUIRE(a.stages.size() == b.stages.size());
  for (std::size_t k = 0; k < a.stages.size(); ++k) {
    BOOST_TEST(a.stages[k].failed == b.stages[k].failed);
    BOOST_TEST(a.stages[k].motor_type == b.stages[k].motor_type);
    BOOST_TEST(a.stages[k].burn_fraction == b.stages[k].burn_fraction);
  }
  BOOST_TEST_REQUIRE(a.motor_types.size() == b.motor_types.size());
  for (std::size_t k = 0; k < a.motor_types.size(); ++k) {
    const MotorType &x = a.motor_types[k], &y = b.motor_types[k];
    BOOST_TEST(x.name == y.name);
    BOOST_TEST(x.thrust.x == y.thrust.x, boost::test_tools::per_element());
    BOOST_TEST(x.thrust.y == y.thrust.y, boost::test_tools::per_element());
    BOOST_TEST(x.thrust_factor == y.thrust_factor);
    BOOST_TEST(x.time_factor == y.time_factor);
    BOOST_TEST(x.isp_s == y.isp_s);
  }
}

struct Counts {
  int burnouts = 0, no_ignitions = 0;
};

/// Samples 0..kSamples-1 of the study through one workspace: the allocation counts and the
/// comparisons with the by-value path. Returns how many failure modes were drawn.
Counts check_study(const std::string& vehicle, const std::string& dispersions_text, const std::string& name) {
  Study s;
  s.nominal = load_vehicle_file(vehicle).vehicle;
  s.spec = parse_dispersions(dispersions_text, name, s.nominal);
  resolve_formulation(s.nominal, s.spec);
  s.run = study_run_options(StudyIntegrator{});
  s.seed = 1;
  const FlightEngine engine(s.run, s.nominal.launch.psi0_rad);
  SampleWorkspace ws(s.nominal);
  Outcome o;
  std::string line;
  Counts c;
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    BOOST_TEST_CONTEXT(name << " sample " << i) {
      // The whole sample as the runner's worker makes it: draw, apply, fly, format.
      const long n = allocations_in([&] { sample_line(s, engine, i, ws, o, line); });
      BOOST_TEST_REQUIRE(o.status != "invalid");  // the shipped specs draw no invalid vehicle here
      if (i > 0) BOOST_TEST(n == 0);  // the first sample sizes the workspace, engine and line

      // The by-value path: a fresh Draw, a fresh copy of the nominal.
      const Draw d = draw_sample(s.spec, s.nominal, s.seed, i);
      BOOST_TEST(d.values == ws.draw.values, boost::test_tools::per_element());
      same_drawn_fields(s.spec, apply_draw(s.spec, s.nominal, d), ws.vehicle);
      BOOST_TEST(line == reference_line(i, d, o));
      for (const auto& st : ws.vehicle.stages) c.no_ignitions += st.failed ? 1 : 0;
      for (const auto& st : ws.vehicle.stages) c.burnouts += st.burn_fraction < 1.0 ? 1 : 0;
    }
  }
  return c;
}
}  // namespace

BOOST_AUTO_TEST_CASE(the_counter_counts) {
  // The replaced operator new is the one the library's containers use: a vector that must
  // allocate is seen inside the window, and nothing is counted outside it.
  BOOST_TEST(allocations_in([] { std::vector<double> v(100, 1.0); BOOST_TEST_REQUIRE(v.size() == 100u); }) >= 1);
  const long before = balsim::testing::g_allocations;
  { std::vector<double> v(100, 1.0); }
  BOOST_TEST(balsim::testing::g_allocations == before);
}

BOOST_AUTO_TEST_CASE(robot9) {
  const std::string f = kVehicles + "robot9_dispersion.yaml";
  check_study(f, read_text_file(f), "robot9_dispersion.yaml");
}

BOOST_AUTO_TEST_CASE(mk66) {
  const std::string f = kVehicles + "mk66_dispersion.yaml";
  check_study(f, read_text_file(f), "mk66_dispersion.yaml");
}

BOOST_AUTO_TEST_CASE(crv7_bats) {
  const std::string d = kVehicles + "dispersions/crv7_bats.yaml";
  check_study(kVehicles + "crv7_bats.yaml", read_text_file(d), "dispersions/crv7_bats.yaml");
}

BOOST_AUTO_TEST_CASE(robot9_with_failure_modes_in_most_samples) {
  // Each sustainer fails to ignite with probability 0.2 and otherwise burns out early with 0.6:
  // over 24 samples of 3 stages, P(no burnout) = 0.52^72 and P(no no-ignition) = 0.8^72, both
  // below 1e-6, so both paths — and undoing them on the next sample — are exercised.
  const Counts c = check_study(kVehicles + "robot9_dispersion.yaml", R"(dispersions:
  parameters:
    - {path: "motors[0].thrust_factor", normal: {sigma: 0.01}, apply: relative}
    - {path: "stages[1].ignition_time_s", uniform: {low: -0.02, high: 0.02}}
  failures:
    - {stage: "sustainer 1", no_ignition_probability: 0.2, early_burnout_probability: 0.6}
    - {stage: "sustainer 2", no_ignition_probability: 0.2, early_burnout_probability: 0.6}
    - {stage: "sustainer 3", no_ignition_probability: 0.2, early_burnout_probability: 0.6}
)", "failures.yaml");
  BOOST_TEST(c.burnouts > 0);
  BOOST_TEST(c.no_ignitions > 0);
}

BOOST_AUTO_TEST_CASE(robot9_with_no_ignitions_only_allocates_nothing) {
  // No-ignition failures keep the vehicle's shape (a stage flag), so every sample after the
  // first must make no allocation: P(no no-ignition in 24 samples of 3 stages) = 0.7^72 < 1e-11.
  const Counts c = check_study(kVehicles + "robot9_dispersion.yaml", R"(dispersions:
  parameters:
    - {path: "motors[0].thrust_factor", normal: {sigma: 0.01}, apply: relative}
  failures:
    - {stage: "sustainer 1", no_ignition_probability: 0.3}
    - {stage: "sustainer 2", no_ignition_probability: 0.3}
    - {stage: "sustainer 3", no_ignition_probability: 0.3}
)", "no_ignitions.yaml");
  BOOST_TEST(c.no_ignitions > 0);
  BOOST_TEST(c.burnouts == 0);
}
