// Dispersion draws (include/balsim/studies/random.hpp, dispersion.hpp): the Philox generator
// against Random123's published known-answer vector, the distributions against their closed-form
// moments, the (seed, i)-only dependence, the wind levels' Gauss–Markov correlation, and what a
// draw does to the Vehicle (nominal unchanged, failure modes, burnout at a fraction of the burn).
#define BOOST_TEST_MODULE dispersion_draws
#include <boost/test/unit_test.hpp>

#include <limits>

#include <Random123/philox.h>

#include <cmath>

#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/physics/propulsion.hpp"
#include "balsim/studies/dispersion.hpp"
#include "balsim/studies/flight_engine.hpp"
#include "balsim/studies/random.hpp"

using namespace balsim;
using namespace balsim::studies;

namespace {
const std::string kDir = std::string(BALSIM_SOURCE_DIR) + "/vehicles";
Vehicle robot9() { return load_vehicle_file(kDir + "/robot9_dispersion.yaml").vehicle; }
DispersionSpec spec_of(const std::string& yaml, const Vehicle& v) { return parse_dispersions(yaml, "test.yaml", v); }
}  // namespace

BOOST_AUTO_TEST_CASE(philox_known_answer_and_uniform_mapping) {
  // Random123 kat_vectors: philox4x32_10, counter 0, key 0 → 6627e8d5 e169c58d bc57ac4c 9b00dbd8.
  r123::Philox4x32 rng;
  const auto r = rng({{0, 0, 0, 0}}, {{0, 0}});
  BOOST_TEST(r.v[0] == 0x6627e8d5u);
  BOOST_TEST(r.v[1] == 0xe169c58du);
  BOOST_TEST(r.v[2] == 0xbc57ac4cu);
  BOOST_TEST(r.v[3] == 0x9b00dbd8u);
  // Our uniform (random.hpp): the top 53 bits of the first two words, plus ½, times 2^-53.
  const std::uint64_t w = (std::uint64_t{0x6627e8d5u} << 32) | 0xe169c58du;
  BOOST_TEST(Stream(0, 0, 0).uniform(0) == (static_cast<double>(w >> 11) + 0.5) * 0x1.0p-53);
}

BOOST_AUTO_TEST_CASE(draws_depend_only_on_seed_and_index) {
  const Vehicle v = robot9();
  const DispersionSpec s = parse_dispersions(read_text_file(kDir + "/robot9_dispersion.yaml"), "r9", v);
  const Draw a = draw_sample(s, v, 42, 17);
  for (std::uint64_t i = 0; i < 17; ++i) (void)draw_sample(s, v, 42, i);  // other samples first
  const Draw b = draw_sample(s, v, 42, 17);
  BOOST_TEST(a.values == b.values, boost::test_tools::per_element());
  BOOST_TEST(draw_sample(s, v, 43, 17).values != a.values);
  BOOST_TEST(draw_sample(s, v, 42, 18).values != a.values);
  BOOST_TEST(a.values.size() == draw_columns(s, v).size());
}

BOOST_AUTO_TEST_CASE(distribution_moments) {
  // n = 40000 draws: the sample mean is within 5 σ/√n of the expectation and the sample sd
  // within 5·sd/√(2n) (≈ 1.8 %) of stddev() — a wrong inverse CDF (e.g. a triangular with the
  // branches swapped) moves them by far more.
  const Vehicle v = robot9();
  const DispersionSpec s = spec_of(R"(dispersions:
  parameters:
    - {path: launch.elevation_deg, normal: {mean: 0.5, sigma: 2, truncate_sigma: 1.5}}
    - {path: launch.azimuth_deg, uniform: {low: -1, high: 3}}
    - {path: launch.roll_deg, triangular: {low: -1, mode: 2, high: 3}}
    - {path: airframe.mass_kg, discrete: {values: [-1, 0, 2], probabilities: [0.2, 0.5, 0.3]}}
)", v);
  const std::size_t n = 40000;
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const Parameter& p = s.parameters[j];
    double sum = 0, ss = 0, lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = draw_sample(s, v, 7, i).values[j] - p.nominal;  // offsets
      sum += d;
      ss += d * d;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double m = sum / n, sd = std::sqrt(ss / n - m * m);
    const double e = p.dist.expectation(), sig = p.dist.stddev();
    BOOST_TEST_CONTEXT(p.path) {
      BOOST_TEST(std::abs(m - e) < 5 * sig / std::sqrt(double(n)) + 1e-9);  // + rounding of deg ↔ rad
      BOOST_TEST(std::abs(sd / sig - 1) < 5 / std::sqrt(2.0 * n));
    }
    if (j == 0) {  // truncation at mean ± 1.5 σ = [−2.5, 3.5]
      BOOST_TEST(lo >= -2.5 - 1e-9);
      BOOST_TEST(hi <= 3.5 + 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(wind_levels_are_gauss_markov) {
  // e_k = ρ e_{k−1} + √(1−ρ²) σ z_k: var σ² at every level, corr(e_k, e_{k+1}) = ρ. n = 20000:
  // the sample correlation's sd is (1−ρ²)/√n = 0.0036 for ρ = 0.7; the band is 5 of those.
  const Vehicle v = robot9();
  const DispersionSpec s = spec_of("dispersions:\n  wind: {level_sigma_mps: 2.0, level_correlation: 0.7}\n", v);
  const std::size_t n = 20000;
  double s01 = 0, s00 = 0, s11 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Draw d = draw_sample(s, v, 3, i);  // columns: level0 dw1, dw2, level1 dw1, ...
    s00 += d.values[0] * d.values[0];
    s11 += d.values[2] * d.values[2];
    s01 += d.values[0] * d.values[2];
  }
  BOOST_TEST(s01 / std::sqrt(s00 * s11) == 0.7, boost::test_tools::tolerance(5 * 0.0036 / 0.7));
  BOOST_TEST(std::sqrt(s11 / n) == 2.0, boost::test_tools::tolerance(0.03));  // 5/√(2n) = 2.5 %
}

BOOST_AUTO_TEST_CASE(nominal_draw_flies_the_nominal_vehicle) {
  // Applying the nominal draw must not change a single bit of the flight.
  const Vehicle v = robot9();
  const DispersionSpec s = parse_dispersions(read_text_file(kDir + "/robot9_dispersion.yaml"), "r9", v);
  RunOptions opt;
  opt.cvode.rtol = 1e-6;
  opt.cvode.atol = 1e-4;
  const FlightEngine e(opt, v.launch.psi0_rad);
  const Outcome a = e.fly(v), b = e.fly(apply_draw(s, v, nominal_draw(s, v)));
  BOOST_TEST(a.ok());
  BOOST_TEST(a.impact_x_m == b.impact_x_m);
  BOOST_TEST(a.impact_y_m == b.impact_y_m);
  BOOST_TEST(a.apogee_m == b.apogee_m);
}

BOOST_AUTO_TEST_CASE(summary_only_flight_matches_the_recorded_one) {
  // RunOptions::record_rows = false must give the summary simulate() gives with rows.
  const Vehicle v = robot9();
  RunOptions opt;
  opt.cvode.rtol = 1e-6;
  opt.cvode.atol = 1e-4;
  const SixDof sys(v);
  const FlightResult full = simulate(sys, opt);
  opt.record_rows = false;
  const FlightResult lean = simulate(sys, opt);
  BOOST_TEST(lean.rows.empty());
  BOOST_TEST(full.summary.range_m == lean.summary.range_m);
  BOOST_TEST(full.summary.cross_range_m == lean.summary.cross_range_m);
  BOOST_TEST(full.summary.apogee_m == lean.summary.apogee_m);
  BOOST_TEST(full.summary.max_mach == lean.summary.max_mach);
  BOOST_TEST(full.summary.max_qbar_pa == lean.summary.max_qbar_pa);
}

BOOST_AUTO_TEST_CASE(failure_modes_change_the_vehicle) {
  const Vehicle v = robot9();
  const DispersionSpec s = spec_of(
      "dispersions:\n  failures:\n    - {stage: \"sustainer 2\", no_ignition_probability: 0.5, early_burnout_probability: 1}\n", v);
  Draw d = nominal_draw(s, v);
  d.values = {1.0, 1.0};  // no ignition
  BOOST_TEST(apply_draw(s, v, d).stages[2].failed);
  d.values = {0.0, 0.25};  // burnout at 25 % of the burn: t_bo − t_ig = 0.25 · CTHRT · τ_last
  const Vehicle c = apply_draw(s, v, d);
  const Propulsion pn(v), pc(c);
  BOOST_TEST(!c.stages[2].failed);
  BOOST_TEST(pc.burnout_time(2) - pc.ignition_time(2) ==
                 0.25 * (pn.burnout_time(2) - pn.ignition_time(2)), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(pc.burnout_time(1) == pn.burnout_time(1));  // the other stages keep their motor
  // The cut is the stage's burn fraction; the vehicle keeps the nominal's motor types.
  BOOST_TEST(c.stages[2].burn_fraction == 0.25);
  BOOST_TEST(c.motor_types.size() == v.motor_types.size());
  for (const double bad : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    Vehicle w = v;
    w.stages[2].burn_fraction = bad;
    BOOST_CHECK_EXCEPTION(validate(w), InputError, [](const InputError& e) {
      return std::string(e.what()).find("burn_fraction") != std::string::npos;
    });
  }
  // With p = 0.5 about half the samples do not ignite; the others all burn out early (q = 1).
  int none = 0;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const Draw x = draw_sample(s, v, 1, i);
    none += x.values[0] == 1.0;
    if (x.values[0] == 0.0) {
      BOOST_TEST(x.values[1] > 0.0);
      BOOST_TEST(x.values[1] < 1.0);
    }
  }
  BOOST_TEST(std::abs(none - 1000) < 5 * std::sqrt(500.0));  // binomial sd √(n p q) = 22
}
