// Every shipped vehicle flies with both integrators: the flight terminates normally, the mass
// drops by exactly the propellant loaded, every stage burns out, and CVODE and RK4 agree.
#define BOOST_TEST_MODULE vehicles_fly
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/simulation.hpp"

using namespace balsim;

namespace {

struct Pair {
  FlightResult cvode, rk4;
  double consumed_kg = 0.0;  ///< closed-form ∫flow dt over every stage's burn (propulsion model)
};

Pair fly_both(const std::string& file) {
  const Vehicle v = load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + file);
  const SixDof sys(v);
  RunOptions c;
  c.cvode.rtol = 1e-10;
  RunOptions r;
  r.integrator = IntegratorKind::Rk4;  // the vehicle file's dt_burn/dt_coast, aligned
  double consumed = 0.0;
  for (std::size_t i = 0; i < v.stages.size(); ++i) consumed += sys.propulsion().propellant_consumed(i);
  return {simulate(sys, c), simulate(sys, r), consumed};
}

void check_vehicle(const std::string& file) {
  const Pair p = fly_both(file);
  for (const FlightResult* r : {&p.cvode, &p.rk4}) {
    BOOST_TEST_CONTEXT(file << (r == &p.cvode ? " cvode" : " rk4")) {
      BOOST_TEST(r->summary.status == "ok");
      // Propellant is a state; the drop equals the closed-form consumption ∫flow dt (which is
      // the loaded propellant when the table's impulse/(Isp g0) reaches it, else a little less:
      // mk66's rounded Isp leaves 3.7e-5 kg) to the integration error of a piecewise-linear
      // flow: CVODE's error control allows atol + rtol·|m| ≈ 1e-8 kg per component (default
      // atol 1e-8), so 1e-7 kg absolute (measured 1.9e-8 kg on mk66); RK4 is exact for it.
      const double drop = r->summary.initial_mass_kg - r->summary.final_mass_kg;
      BOOST_TEST(std::abs(drop - p.consumed_kg) < 1e-7);
      BOOST_TEST(drop <= r->summary.propellant_loaded_kg * (1 + 1e-12));
      BOOST_TEST(drop >= 0.99 * r->summary.propellant_loaded_kg);  // the 1 % consistency bound
      for (const auto& st : r->summary.stages)
        if (!st.failed) BOOST_TEST(st.burnout_time_s.has_value(), "stage " << st.name << " burns out");
      BOOST_TEST(r->summary.apogee_from_event);
      BOOST_TEST(r->summary.rail_exit_time_s.has_value());
    }
  }
  // RK4 at the files' steps (DEL2/DEL1 ~ 1e-3/1e-2 s, aligned) is accurate to ~1e-7 relative
  // on these flights (measured 4e-8 on robot9's range); 1e-5 catches any event or step
  // handling error, which would show at the 1e-4 level or worse.
  BOOST_TEST(p.rk4.summary.range_m == p.cvode.summary.range_m, boost::test_tools::tolerance(1e-5));
  BOOST_TEST(p.rk4.summary.apogee_m == p.cvode.summary.apogee_m, boost::test_tools::tolerance(1e-5));
  BOOST_TEST(p.rk4.summary.flight_time_s == p.cvode.summary.flight_time_s, boost::test_tools::tolerance(1e-5));
}

}  // namespace

BOOST_AUTO_TEST_CASE(mk66) {
  check_vehicle("mk66.yaml");
  // Public performance (vehicles/data/mk66/README.md): "roughly Mach 2" at burnout, "about 7.5 km"
  // maximum range; the shipped file launches at 30°, not at the maximum-range elevation
  // (validation/ does that search). ±15 % is what "roughly"/"about" can defend.
  const Pair p = fly_both("mk66.yaml");
  const auto& st = p.cvode.summary.stages.at(0);
  BOOST_TEST(*st.burnout_mach > 1.7);
  BOOST_TEST(*st.burnout_mach < 2.3);
  BOOST_TEST(p.cvode.summary.range_m > 0.85 * 7500.0);
  BOOST_TEST(p.cvode.summary.range_m < 1.15 * 7500.0);
}

BOOST_AUTO_TEST_CASE(robot9) { check_vehicle("robot9.yaml"); }

BOOST_AUTO_TEST_CASE(crv7_bats) { check_vehicle("crv7_bats.yaml"); }
