// balsim — the flight's state-event functions (make_problem): the batched Problem::g_all that
// the integrators call (one SixDof::evaluate for all six) must give, bit for bit, what each
// event's own g gives, and each g must be the documented function of a fresh flight point.
#define BOOST_TEST_MODULE event_functions
#include <boost/test/unit_test.hpp>

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/cvode_integrator.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/physics/launcher.hpp"
#include "balsim/sim/simulation.hpp"

using namespace balsim;

namespace {

Vehicle robot9() { return load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/robot9.yaml"); }

std::size_t index_of(const Problem& p, const std::string& name) {
  for (std::size_t i = 0; i < p.state_events.size(); ++i)
    if (p.state_events[i].name == name) return i;
  throw std::logic_error("no event " + name);
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// States along a flight (every 37th recorded row: on the rail, burning, coasting), with modes.
struct Point {
  double t;
  std::vector<double> y;
  int mode;
};
std::vector<Point> points(const SixDof& sys) {
  RunOptions o;
  o.cvode.rtol = 1e-6;
  const FlightResult r = simulate(sys, o);
  std::vector<Point> out;
  for (std::size_t i = 0; i < r.rows.size(); i += 37) out.push_back({r.rows[i][0], r.row_state[i], r.row_mode[i]});
  out.push_back({r.rows[1][0], r.row_state[1], r.row_mode[1]});  // the first sample: on the rail
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(batched_event_values_equal_each_event_function) {
  const SixDof sys(robot9());
  const Problem p = make_problem(sys, 0.0);
  BOOST_REQUIRE(p.g_all);
  const auto pts = points(sys);
  BOOST_REQUIRE(pts.size() > 5);
  std::vector<double> all(p.state_events.size());
  for (const auto& pt : pts) {
    Branch b;
    b.mode = pt.mode;
    event_values(p, pt.t, pt.y, b, all);
    for (std::size_t i = 0; i < all.size(); ++i)
      BOOST_TEST(bits(all[i]) == bits(p.state_events[i].g(pt.t, pt.y, b)),
                 p.state_events[i].name << " at t = " << pt.t);
  }
}

BOOST_AUTO_TEST_CASE(event_functions_are_the_documented_functions_of_the_flight_point) {
  const SixDof sys(robot9());
  const Problem p = make_problem(sys, 0.0);
  const auto& v = sys.vehicle();
  const StateLayout S = sys.layout();
  const std::size_t apo = index_of(p, "apogee"), lift = index_of(p, "liftoff"),
                    rail = index_of(p, "rail_exit"), term = index_of(p, "termination");
  bool saw_held_or_sliding = false;
  for (const auto& pt : points(sys)) {
    Branch b;
    b.mode = pt.mode;
    FlightPoint fp;
    sys.evaluate(pt.t, pt.y, b, fp);
    const auto mode = static_cast<LaunchMode>(pt.mode);
    const Vec3 r(pt.y[S.r_I], pt.y[S.r_I + 1], pt.y[S.r_I + 2]);
    BOOST_TEST(bits(p.state_events[apo].g(pt.t, pt.y, b)) == bits(fp.v_I.z()));
    BOOST_TEST(bits(p.state_events[lift].g(pt.t, pt.y, b)) ==
               bits(mode == LaunchMode::Held ? fp.udot_free : 1.0));
    BOOST_TEST(bits(p.state_events[rail].g(pt.t, pt.y, b)) ==
               bits(mode == LaunchMode::Free ? 1.0 : rail_distance(v.launch, r) - v.launch.rail_length_m));
    BOOST_TEST(bits(p.state_events[term].g(pt.t, pt.y, b)) == bits(-r.z() - v.sim.alt_stop_m));
    saw_held_or_sliding = saw_held_or_sliding || mode != LaunchMode::Free;
  }
  BOOST_TEST(saw_held_or_sliding);  // the rail branch of the functions was exercised
}

BOOST_AUTO_TEST_CASE(each_problem_follows_its_own_system) {
  // Same state, different atmospheres: max_qbar's rate follows each problem's own density.
  Vehicle hot = robot9();
  hot.atmosphere.dev_alt_m = {0.0};
  hot.atmosphere.dev_temperature_pct = {10.0};
  hot.atmosphere.dev_pressure_pct = {-5.0};
  const SixDof a(robot9()), b(hot);
  const Problem pa = make_problem(a, 0.0), pb = make_problem(b, 0.0);
  const std::size_t q = index_of(pa, "max_qbar");
  int compared = 0;
  for (const auto& pt : points(a)) {
    Branch br;
    br.mode = pt.mode;
    FlightPoint fa;
    a.evaluate(pt.t, pt.y, br, fa);
    if (fa.aero.V <= 1.0) continue;
    BOOST_TEST(pa.state_events[q].g(pt.t, pt.y, br) != pb.state_events[q].g(pt.t, pt.y, br));
    ++compared;
  }
  BOOST_TEST(compared > 3);
}

BOOST_AUTO_TEST_CASE(a_batched_form_that_disagrees_is_refused) {
  // validate_problem compares g_all with the individual g's at (t0, y0).
  const SixDof sys(robot9());
  Problem p = make_problem(sys, 0.0);
  const auto good = p.g_all;
  p.g_all = [good](double t, ConstVec y, const Branch& br, Vec out) {
    good(t, y, br, out);
    out[2] += 1.0;
  };
  BOOST_CHECK_EXCEPTION(integrate_cvode(p, CvodeSettings{}, [](const Record&) {}), std::invalid_argument,
                        [](const std::invalid_argument& e) {
                          return std::string(e.what()).find("apogee") != std::string::npos;
                        });
}
