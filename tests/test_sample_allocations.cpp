// A dispersion sample allocates nothing after the first (docs/dispersion.md, "How a sample is
// drawn and applied"): global operator new is replaced here by a counting one, and for the
// robot9, mk66 and crv7_bats dispersion specs (plus robot9 with failure modes in most samples,
// so that early burnouts and no-ignitions are drawn and undone) draw_sample + apply_draw into a
// SampleWorkspace + format_sample_line of samples 1..N-1 must make no allocation at all. The
// flights between them are not counted (FlightEngine is another part's). Each in-place vehicle
// must equal the by-value path's fresh copy of the nominal with the same draw applied, on every
// field a draw changes, and each line must equal the one samples.csv has always had (formatted
// here independently, as "{:.17g}" per number and the reason quoted).
#define BOOST_TEST_MODULE sample_allocations
#include <boost/test/unit_test.hpp>

#include <fmt/format.h>

#include <cstdlib>
#include <new>

#include "balsim/error.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/montecarlo.hpp"

namespace {
bool g_counting = false;
long g_allocations = 0;

void* counted(std::size_t n, std::size_t align = 0) {
  if (g_counting) ++g_allocations;
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
  return p;
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = counted(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
// GCC warns (-Wmismatched-new-delete) that free() does not match operator new: it does here,
// both are replaced together.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace balsim;
using namespace balsim::studies;

namespace {
const std::string kVehicles = std::string(BALSIM_SOURCE_DIR) + "/vehicles/";
constexpr std::uint64_t kSamples = 24;  // the brief's N >= 20, a little over

/// Allocations made by f().
template <class F>
long allocations_in(F&& f) {
  const long before = g_allocations;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations - before;
}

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
  SampleWorkspace ws(s.spec, s.nominal);
  std::string line;
  Counts c;
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    BOOST_TEST_CONTEXT(name << " sample " << i) {
      bool invalid = false;
      long n = allocations_in([&] {
        draw_sample(s.spec, s.nominal, s.seed, i, ws.draw);
        try {
          ws.apply(s.spec, s.nominal);
        } catch (const InputError&) {
          invalid = true;  // the exception itself allocates: such a sample is not counted
        }
      });
      BOOST_TEST_REQUIRE(!invalid);  // the shipped specs draw no invalid vehicle in these samples
      // apply_draw ends with validate(), which the model owns: what it allocates on its own for
      // this very vehicle is measured apart and is all the window may hold (0 once validate()
      // allocates nothing for a valid vehicle).
      const long by_validate = allocations_in([&] { validate(ws.vehicle); });
      const Outcome o = engine.fly(ws.vehicle);
      n += allocations_in([&] { format_sample_line(line, i, ws.draw, o); });
      if (i > 0) BOOST_TEST(n == by_validate);  // the first sample sizes the draw and the line

      // The by-value path: a fresh Draw, a fresh copy of the nominal.
      const Draw d = draw_sample(s.spec, s.nominal, s.seed, i);
      BOOST_TEST(d.values == ws.draw.values, boost::test_tools::per_element());
      same_drawn_fields(s.spec, apply_draw(s.spec, s.nominal, d), ws.vehicle);
      BOOST_TEST(line == reference_line(i, d, o));
      for (const auto& st : ws.vehicle.stages) c.no_ignitions += st.failed ? 1 : 0;
      c.burnouts += static_cast<int>(ws.vehicle.motor_types.size() - s.nominal.motor_types.size());
    }
  }
  return c;
}
}  // namespace

BOOST_AUTO_TEST_CASE(the_counter_counts) {
  // The replaced operator new is the one the library's containers use: a vector that must
  // allocate is seen inside the window, and nothing is counted outside it.
  BOOST_TEST(allocations_in([] { std::vector<double> v(100, 1.0); BOOST_TEST_REQUIRE(v.size() == 100u); }) >= 1);
  const long before = g_allocations;
  { std::vector<double> v(100, 1.0); }
  BOOST_TEST(g_allocations == before);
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
