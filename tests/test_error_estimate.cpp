// `balsim run --error-estimate` (sim/error_estimate.hpp): on a flight with a closed form the
// estimate bounds the true error (× a stated safety factor) and is not absurdly pessimistic;
// the summary.json schema and the terminal line; the CLI.
//
// Closed form: no aerodynamic coefficients, constant gravity g, launched from rest at θ = 60°, no
// rail, a constant-thrust on-axis motor (T = c ṁ, c = Isp g0) burning for t_b, no torque so the
// attitude stays fixed. Along the body axis the thrust gives w(t) = c ln(m0/m(t)) and
// D(t) = c [t − (m(t)/ṁ) ln(m0/m(t))]; gravity adds −g t and −½ g t² vertically. After burnout
// the flight is a vacuum parabola down to the launch height (termination at alt_stop = 0).
// The burn is not polynomial (log terms), so both CVODE and RK4 make real truncation errors.
#define BOOST_TEST_MODULE error_estimate
#include <boost/test/unit_test.hpp>


#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "balsim/error.hpp"
#include "balsim/io/output.hpp"
#include "balsim/sim/error_estimate.hpp"
#include "closed_form_vehicles.hpp"
#include "cli_helpers.hpp"

using namespace balsim;
using balsim::testing::run_balsim;
using balsim::testing::slurp;
using balsim::testing::kPi;
namespace fs = std::filesystem;

namespace {

constexpr double kThrust = 5000.0, kBurn = 2.0137, kIsp = 220.0, kTheta = 60.0 * kPi / 180.0;

Vehicle burn_and_coast() {
  Vehicle v = balsim::testing::inert_body(20.0);
  balsim::testing::add_constant_motor(v, kThrust, kBurn, kIsp);
  v.launch.theta0_rad = kTheta;
  v.sim.t_stop_s = 200.0;
  v.sim.sample_dt_s = 0.5;
  return v;
}

struct Exact {
  double range, apogee, apogee_time, flight_time, impact_speed, burnout_speed;
};

Exact exact(double m0, double g) {
  const double c = kIsp * kIspG0, mprop = kThrust * kBurn / c, mdot = mprop / kBurn, m1 = m0 - mprop;
  const double L = std::log(m0 / m1);
  const double w = c * L, D = c * (kBurn - (m1 / mdot) * L);
  const double xb = D * std::cos(kTheta), hb = D * std::sin(kTheta) - 0.5 * g * kBurn * kBurn;
  const double vx = w * std::cos(kTheta), vu = w * std::sin(kTheta) - g * kBurn;
  Exact e;
  e.apogee_time = kBurn + vu / g;
  e.apogee = hb + vu * vu / (2 * g);
  const double tc = (vu + std::sqrt(vu * vu + 2 * g * hb)) / g;
  e.flight_time = kBurn + tc;
  e.range = xb + vx * tc;
  e.impact_speed = std::sqrt(vx * vx + vu * vu + 2 * g * hb);
  e.burnout_speed = std::hypot(vx, vu);
  return e;
}

struct Compared {
  std::string key;
  double true_error, estimate;
};

/// The estimated quantities that have a closed form, with their true errors.
std::vector<Compared> compare(const ErrorEstimateReport& rep, const Exact& x) {
  std::vector<Compared> out;
  for (const auto& q : rep.quantities) {
    double ex = std::numeric_limits<double>::quiet_NaN();
    if (q.stage) {
      if (*q.stage == 1 && q.key == "burnout_speed_mps") ex = x.burnout_speed;
    } else if (q.key == "range_m") {
      ex = x.range;
    } else if (q.key == "apogee_m") {
      ex = x.apogee;
    } else if (q.key == "apogee_time_s") {
      ex = x.apogee_time;
    } else if (q.key == "flight_time_s") {
      ex = x.flight_time;
    } else if (q.key == "impact_speed_mps") {
      ex = x.impact_speed;
    }
    if (std::isfinite(ex)) out.push_back({q.key, std::abs(q.value - ex), q.error_estimate});
  }
  return out;
}

/// Round-off level of the closed form and of the integrated value: relative 1e-13 of the quantity
/// (the closed form evaluates logs and square roots of O(1e4) numbers; the run adds ~1e4 steps).
double roundoff(const std::string& key, const Exact& x) {
  const double scale = key == "range_m"         ? x.range
                       : key == "apogee_m"      ? x.apogee
                       : key.find("time") != std::string::npos ? x.flight_time
                                                               : x.impact_speed;
  return 1e-13 * scale;
}

}  // namespace

BOOST_AUTO_TEST_CASE(closed_form_matches_a_tight_run) {
  // The closed form itself (and the model's agreement with it) at rtol 1e-13: 1e-9 relative.
  const SixDof sys(burn_and_coast());
  RunOptions o;
  o.cvode.rtol = 1e-13;
  o.cvode.atol = 1e-11;
  const FlightResult r = simulate(sys, o);
  BOOST_REQUIRE_EQUAL(r.summary.status, "ok");
  const Exact x = exact(r.summary.initial_mass_kg, sys.vehicle().gravity.g0_mps2);
  BOOST_TEST(r.summary.range_m == x.range, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.apogee_m == x.apogee, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.apogee_time_s == x.apogee_time, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.flight_time_s == x.flight_time, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.impact_speed_mps == x.impact_speed, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(*r.summary.stages.at(1).burnout_speed_mps == x.burnout_speed, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(cvode_estimate_bounds_the_true_error) {
  // Safety factor 2: the rerun at rtol/100 has an error ≤ 10 % of the primary's when CVODE's global
  // error scales at least like tol^0.5; the factor 2 covers that and the estimate's own spread
  // (0.9–1.2 × the true error on robot9, validation/convergence.md).
  constexpr double kSafety = 2.0;
  // "Not absurdly pessimistic": the median over all quantities and tolerances of estimate/true error
  // stays below 10, and no single estimate exceeds 1e3 × the true error unless that error is itself
  // at round-off (then the estimate only needs to be ≤ 1e3 × the round-off level).
  const SixDof sys(burn_and_coast());
  std::vector<double> ratios;
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    RunOptions o;
    o.cvode.rtol = rtol;
    o.cvode.atol = 100.0 * rtol;  // the run command's default pair ratio (1e-10 / 1e-8)
    const FlightResult r = simulate(sys, o);
    BOOST_REQUIRE_EQUAL(r.summary.status, "ok");
    const ErrorEstimateReport rep = estimate_run_errors(sys, o, r);
    BOOST_REQUIRE(rep.available);
    BOOST_TEST(rep.plan.check.cvode.rtol == rtol / 100);
    BOOST_TEST(rep.plan.check.cvode.atol == o.cvode.atol / 100);
    const Exact x = exact(r.summary.initial_mass_kg, sys.vehicle().gravity.g0_mps2);
    const auto cmp = compare(rep, x);
    BOOST_REQUIRE_EQUAL(cmp.size(), 6u);
    for (const auto& c : cmp) {
      const double ro = roundoff(c.key, x);
      BOOST_TEST_MESSAGE(fmt::format("cvode rtol {:g} {:<18} true {:.3e} estimate {:.3e} ratio {:.3g}", rtol, c.key,
                                     c.true_error, c.estimate, c.estimate / c.true_error));
      BOOST_TEST_CONTEXT("rtol " << rtol << " " << c.key << " true " << c.true_error << " est " << c.estimate) {
        BOOST_TEST(c.true_error <= kSafety * c.estimate + ro);
        BOOST_TEST(c.estimate <= 1e3 * std::max(c.true_error, ro));
      }
      if (c.true_error > 100 * ro) ratios.push_back(c.estimate / c.true_error);
    }
  }
  BOOST_REQUIRE_GE(ratios.size(), 20u);
  std::sort(ratios.begin(), ratios.end());
  BOOST_TEST(ratios[ratios.size() / 2] < 10.0);
  BOOST_TEST(ratios[ratios.size() / 2] > 0.5);
  // The README's claim, asserted: on this flight every CVODE estimate (above round-off) is
  // 0.9–1.0 × the true error (measured 0.947–0.986, the README's figure). The estimate is
  // |y(tol) − y(tol/100)|: the true error minus the check run's own (same sign here), so it lies
  // in [0.9, 1] when the check run's error is ≤ 10 % of the primary's. The bounds fail an
  // estimator 10 % off in either direction, let alone one 5 × too pessimistic.
  BOOST_TEST_MESSAGE("cvode estimate/true error: " << ratios.front() << " … " << ratios.back());
  BOOST_TEST(ratios.front() >= 0.9);
  BOOST_TEST(ratios.back() <= 1.0);
}

BOOST_AUTO_TEST_CASE(rk4_richardson_estimate_bounds_the_true_error) {
  // Aligned rk4 (burnout at 2.0137 s is a step end): fourth order in the burn, exact in the
  // parabolic coast, so e(h) ≈ |y_h − y_{h/2}|·16/15. Safety factor 2 covers the O(h⁵) term at
  // these steps (h·ṁ/m ≤ 0.02). The steps are large on purpose: at dt = 0.01 the truncation error
  // of this short burn (~1e-9 m in range) is down at the round-off of ~7500 coast steps.
  constexpr double kSafety = 2.0;
  const SixDof sys(burn_and_coast());
  BOOST_TEST(richardson_factor(true) == 16.0 / 15.0);
  for (double dt : {0.2, 0.1, 0.05}) {
    RunOptions o;
    o.integrator = IntegratorKind::Rk4;
    o.rk4 = {dt, dt, true};
    const FlightResult r = simulate(sys, o);
    BOOST_REQUIRE_EQUAL(r.summary.status, "ok");
    const ErrorEstimateReport rep = estimate_run_errors(sys, o, r);
    BOOST_REQUIRE(rep.available);
    BOOST_TEST(rep.plan.check.rk4.dt_burn == dt / 2);
    BOOST_TEST(rep.plan.check.rk4.dt_coast == dt / 2);
    const Exact x = exact(r.summary.initial_mass_kg, sys.vehicle().gravity.g0_mps2);
    for (const auto& c : compare(rep, x)) {
      const double ro = roundoff(c.key, x);
      BOOST_TEST_MESSAGE(fmt::format("rk4 dt {:g} {:<18} true {:.3e} estimate {:.3e} ratio {:.3g}", dt, c.key,
                                     c.true_error, c.estimate, c.estimate / c.true_error));
      BOOST_TEST_CONTEXT("dt " << dt << " " << c.key << " true " << c.true_error << " est " << c.estimate) {
        BOOST_TEST(c.true_error <= kSafety * c.estimate + ro);
        BOOST_TEST(c.estimate <= 1e3 * std::max(c.true_error, ro));
        // Fourth order, asymptotic: the estimate is within a factor 2 either way.
        if (c.true_error > 100 * ro) BOOST_TEST(c.estimate < 2.0 * c.true_error);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(summary_json_schema_and_text) {
  const Vehicle v = burn_and_coast();
  const SixDof sys(v);
  RunOptions o;
  o.cvode.rtol = 1e-8;
  o.cvode.atol = 1e-6;
  const FlightResult r = simulate(sys, o);
  nlohmann::json j = summary_json(v, r);
  BOOST_TEST(j["apogee_m"].is_number());  // without an estimate: plain numbers
  const ErrorEstimateReport rep = estimate_run_errors(sys, o, r);
  const nlohmann::json plain = j;
  apply_error_estimates(j, rep);
  // The summary keeps its shape and values: only the "error_estimate" object is added.
  nlohmann::json without = j;
  without.erase("error_estimate");
  BOOST_TEST(without == plain);
  const nlohmann::json& e = j["error_estimate"]["estimates"];
  BOOST_TEST(e["apogee_m"].get<double>() > 0.0);
  for (const char* k : {"range_m", "cross_range_m", "ground_range_m", "apogee_above_launch_m", "apogee_time_s",
                        "flight_time_s", "impact_speed_mps", "max_mach", "max_qbar_pa", "final_mass_kg"})
    BOOST_TEST((e.contains(k) && e[k].is_number()), k);
  BOOST_TEST(e["stages"][1]["burnout_speed_mps"].get<double>() > 0.0);
  BOOST_TEST(e["stages"][1]["name"] == j["stages"][1]["name"]);
  BOOST_TEST(!e["stages"][0].contains("burnout_speed_mps"));  // the failed stage: nothing to estimate
  BOOST_TEST(!e.contains("initial_mass_kg"));                // an input, not integrated
  BOOST_TEST(j["error_estimate"]["method"] == "cvode_tolerance_over_100");
  BOOST_TEST(j["error_estimate"]["check_settings"]["rtol"].get<double>() == 1e-10);
  BOOST_TEST(j["error_estimate"]["available"].get<bool>());
  const std::string t = error_estimate_text(rep);
  BOOST_TEST(t.find("apogee") != std::string::npos);
  BOOST_TEST(t.find(" m ± ") != std::string::npos);

  RunOptions leg;
  leg.integrator = IntegratorKind::Legacy;
  BOOST_CHECK_THROW(plan_error_estimate(sys, leg), InputError);
}

BOOST_AUTO_TEST_CASE(cli_run_error_estimate) {
  const std::string vehicle = std::string(BALSIM_SOURCE_DIR) + "/vehicles/mk66.yaml";
  const fs::path d1 = "error_estimate_cli/plain", d2 = "error_estimate_cli/est", d3 = "error_estimate_cli/rk4";
  for (const auto& d : {d1, d2, d3}) fs::remove_all(d);
  BOOST_REQUIRE_EQUAL(run_balsim("run " + vehicle + " -q --output-dir " + d1.string(), "ee1.log"), 0);
  BOOST_REQUIRE_EQUAL(run_balsim("run " + vehicle + " --error-estimate --output-dir " + d2.string(), "ee2.log"), 0);
  BOOST_REQUIRE_EQUAL(
      run_balsim("run " + vehicle + " --integrator rk4 --error-estimate -q --output-dir " + d3.string(), "ee3.log"), 0);
  const auto j1 = nlohmann::json::parse(slurp(d1 / "summary.json"));
  const auto j2 = nlohmann::json::parse(slurp(d2 / "summary.json"));
  const auto j3 = nlohmann::json::parse(slurp(d3 / "summary.json"));
  BOOST_TEST(j1["apogee_m"].is_number());
  BOOST_TEST(!j1.contains("error_estimate"));
  BOOST_TEST(j2["apogee_m"].get<double>() == j1["apogee_m"].get<double>());  // same run, same shape
  BOOST_TEST(j2["error_estimate"]["estimates"]["apogee_m"].get<double>() > 0.0);
  BOOST_TEST(j3["error_estimate"]["method"] == "richardson_half_step");
  const std::string out = slurp("ee2.log");
  BOOST_TEST(out.find("estimated integration errors") != std::string::npos);
  BOOST_TEST(out.find(" m ± ") != std::string::npos);
}
