// ERKStep's step end: the root functions there take the event values from the rhs evaluation
// ARKODE has just made at the same (t, y, branch) (Problem::shared_evaluation, ErkSettings::
// share_step_end; docs/integrators.md, "One evaluation at the step end"). The reuse is exact or
// it is a bug: every output with it must be byte for byte the output without it, and the count
// of served evaluations must be the one the order of ARKODE's calls implies.
#define BOOST_TEST_MODULE shared_step_end
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/simulation.hpp"
#include "integrator_toys.hpp"

using namespace balsim;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// trajectory.csv, events.csv and summary.json of a flight as `balsim run` writes them, with
/// the one field that cannot repeat (the wall-clock time) zeroed.
std::string files(const Vehicle& v, FlightResult r) {
  r.integration.stats.wall_time_s = 0.0;
  return trajectory_csv(r) + "\n--\n" + events_csv(r) + "\n--\n" + summary_json(v, r).dump(2);
}

/// The toy's shared evaluation: rhs y' = −y keeps ydot, and the event value g = y − 1/2 is read
/// from the KEPT derivative only (−ydot − 1/2, exact), never from its arguments: if the
/// integrator served events() at any point but the kept one, g would be a neighbour's value and
/// the located time would move.
struct KeptDecay final : SharedEvaluation {
  double kept_ydot = 0.0;
  void rhs(double, ConstVec y, Vec ydot, const Branch&) override { kept_ydot = ydot[0] = -y[0]; }
  void events(double, ConstVec, const Branch&, Vec out) const override { out[0] = -kept_ydot - 0.5; }
};

}  // namespace

BOOST_AUTO_TEST_CASE(toy_event_from_the_kept_point_is_the_event_without_it) {
  toys::Decay sys;
  Problem p;
  p.system = &sys;
  p.y0 = {1.0};
  p.t_end = 5.0;
  p.sample_dt = 0.25;
  p.state_events.push_back({"half", Direction::Falling, [](double, ConstVec y, const Branch&) { return y[0] - 0.5; },
                            true, {}});
  p.shared_evaluation = [](std::unique_ptr<SharedEvaluation>& slot) { slot = std::make_unique<KeptDecay>(); };
  for (const char* table : {"cash-karp-6-4-5", "dormand-prince-7-4-5", "bogacki-shampine-4-2-3", "verner-8-5-6"}) {
    BOOST_TEST_CONTEXT(table) {
      ErkSettings s;
      s.table = table;
      s.rtol = 1e-8;
      s.atol = 1e-10;
      const IntegrationResult a = integrate_erk(p, s, {});
      s.share_step_end = false;
      const IntegrationResult b = integrate_erk(p, s, {});
      BOOST_TEST(a.status == Status::TerminalEvent);
      BOOST_TEST(a.t_final == b.t_final);
      BOOST_TEST(same_bits(a.y_final, b.y_final));
      BOOST_TEST(a.stats.steps == b.stats.steps);
      BOOST_TEST(a.stats.rhs_evals == b.stats.rhs_evals);
      BOOST_TEST(a.stats.root_evals == b.stats.root_evals);
      // y = e^{−t} = 1/2 at t = ln 2; 1e-7 s: the root finder's tolerance (≈ 100 ε t) plus the
      // step's local error at rtol 1e-8, far below it.
      BOOST_TEST(std::abs(a.t_final - std::log(2.0)) < 1e-7);
      // One served evaluation at each step end (no stop times, no restarts here); none at the
      // start, where ARKODE's first-step estimate evaluates f at other points between f(t0, y0)
      // and the root functions there.
      BOOST_TEST(a.stats.shared_root_evals == a.stats.steps);
      BOOST_TEST(b.stats.shared_root_evals == 0);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_shared_evaluation_that_is_not_the_rhs_and_events_is_rejected) {
  // Checked at (t0, y0) when the run starts (as Problem::g_all is): a rhs or events() that differ
  // from the system's rhs or the state events are a std::invalid_argument, not a silent change.
  struct OffRhs final : SharedEvaluation {
    void rhs(double, ConstVec y, Vec ydot, const Branch&) override { ydot[0] = -y[0] * (1.0 + 1e-16 * 4); }
    void events(double, ConstVec y, const Branch&, Vec out) const override { out[0] = y[0] - 0.5; }
  };
  struct OffEvents final : SharedEvaluation {
    void rhs(double, ConstVec y, Vec ydot, const Branch&) override { ydot[0] = -y[0]; }
    void events(double, ConstVec y, const Branch&, Vec out) const override { out[0] = y[0] - 0.25; }
  };
  toys::Decay sys;
  Problem p;
  p.system = &sys;
  p.y0 = {1.0};
  p.t_end = 1.0;
  p.state_events.push_back({"half", Direction::Falling, [](double, ConstVec y, const Branch&) { return y[0] - 0.5; },
                            true, {}});
  p.shared_evaluation = [](std::unique_ptr<SharedEvaluation>& slot) { slot = std::make_unique<OffRhs>(); };
  BOOST_CHECK_THROW(integrate_erk(p, ErkSettings{}, {}), std::invalid_argument);
  p.shared_evaluation = [](std::unique_ptr<SharedEvaluation>& slot) { slot = std::make_unique<OffEvents>(); };
  BOOST_CHECK_THROW(integrate_erk(p, ErkSettings{}, {}), std::invalid_argument);
  ErkSettings off;
  off.share_step_end = false;  // not used: nothing to check
  BOOST_TEST(integrate_erk(p, off, {}).status == Status::TerminalEvent);
}

BOOST_AUTO_TEST_CASE(vehicle_files_are_byte_identical_with_and_without_the_shared_step_end) {
  // The three shipped vehicles, every stepper (CVODE Adams and BDF and RK4 never share; ERK with
  // four tables: not FSAL, FSAL, FSAL of order 3, and a table whose appended stage makes it
  // FSAL-safe), at the dispersion preset's tolerances, with rows (dense output at every sample).
  struct Case {
    const char* label;
    IntegratorKind kind;
    CvodeSettings::Method method;
    const char* table;
  };
  const Case cases[] = {{"cvode adams", IntegratorKind::Cvode, CvodeSettings::Method::Adams, ""},
                        {"cvode bdf", IntegratorKind::Cvode, CvodeSettings::Method::Bdf, ""},
                        {"rk4", IntegratorKind::Rk4, CvodeSettings::Method::Adams, ""},
                        {"erk", IntegratorKind::Erk, CvodeSettings::Method::Adams, "cash-karp-6-4-5"},
                        {"erk", IntegratorKind::Erk, CvodeSettings::Method::Adams, "dormand-prince-7-4-5"},
                        {"erk", IntegratorKind::Erk, CvodeSettings::Method::Adams, "bogacki-shampine-4-2-3"},
                        {"erk", IntegratorKind::Erk, CvodeSettings::Method::Adams, "verner-8-5-6"}};
  for (const char* name : {"mk66", "robot9", "crv7_bats"}) {
    const Vehicle v = load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
    const SixDof sys(v);
    for (const Case& c : cases) {
      BOOST_TEST_CONTEXT(name << " " << c.label << " " << c.table) {
        RunOptions o;
        o.integrator = c.kind;
        apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);
        o.cvode.method = c.method;
        if (c.kind == IntegratorKind::Erk) o.erk.table = c.table;
        const FlightResult a = simulate(sys, o);
        o.erk.share_step_end = false;
        const FlightResult b = simulate(sys, o);
        BOOST_TEST(a.summary.status == "ok");
        BOOST_TEST(files(v, a) == files(v, b));
        BOOST_TEST(same_bits(a.integration.y_final, b.integration.y_final));
        const SolverStats &sa = a.integration.stats, &sb = b.integration.stats;
        BOOST_TEST(sa.steps == sb.steps);
        BOOST_TEST(sa.rhs_evals == sb.rhs_evals);
        BOOST_TEST(sa.root_evals == sb.root_evals);
        BOOST_TEST(sb.shared_root_evals == 0);
        if (c.kind == IntegratorKind::Erk) {
          // ARKODE's order at every accepted step's end: f(t_{n+1}, y_{n+1}), then the root
          // functions there (arkRootCheck3): one served evaluation per step, except where the
          // step was shortened to a stop time (the segment end replaces t_n + h, which differs
          // from it by rounding: a miss, as it must be) — at most one step per time event.
          // More are served where ARKODE evaluates the roots twice at one point (after a
          // restart, arkRootCheck1/2); never more than all of them.
          const std::size_t n_time = make_problem(sys, 0.0).time_events.size();
          BOOST_TEST(sa.shared_root_evals >= sa.steps - static_cast<long>(n_time));
          BOOST_TEST(sa.shared_root_evals <= sa.root_evals);
          BOOST_TEST_MESSAGE(name << " " << c.table << ": " << sa.shared_root_evals << " of " << sa.root_evals
                                  << " event evaluations served by the rhs, "
                                  << double(sa.shared_root_evals) / double(sa.steps) << " per step");
        } else {
          BOOST_TEST(sa.shared_root_evals == 0);
        }
      }
    }
  }
}
