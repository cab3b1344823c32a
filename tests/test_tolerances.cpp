// Per-group absolute tolerances (CvodeSettings/ErkSettings::atol_groups, Problem::state_groups),
// `simulation.rtol` / `simulation.atol` in the vehicle file and their precedence with the
// command line's --accuracy / --rtol / --atol (docs/integrators.md, "Tolerances").
#define BOOST_TEST_MODULE tolerances
#include <boost/test/unit_test.hpp>

#include <string>

#include "balsim/balsim.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/integrator.hpp"
#include "integrator_toys.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
using fixture::edit;
using fixture::expect_error;
using fixture::kMinimal;
using fixture::line_of;

namespace {

IntegrationResult fly(const Problem& p, IntegratorKind k, double atol, std::optional<AbsTolGroups> g) {
  IntegratorSettings s;
  s.kind = k;
  s.cvode.rtol = s.erk.rtol = 1e-6;
  s.cvode.atol = s.erk.atol = atol;
  s.cvode.atol_groups = s.erk.atol_groups = g;
  return integrate(p, s, {});
}

}  // namespace

BOOST_AUTO_TEST_CASE(each_component_gets_its_groups_tolerance) {
  // An oscillator whose two components are both in one group: only that group's atol may act.
  // With the other groups set to anything, the run must be the scalar-atol run bit for bit (the
  // per-component vector path, CVodeSVtolerances / ERKStepSVtolerances, with equal entries).
  const toys::Oscillator osc;
  for (IntegratorKind k : {IntegratorKind::Cvode, IntegratorKind::Erk})
    for (StateGroup grp : {StateGroup::Position, StateGroup::Velocity, StateGroup::Propellant}) {
      Problem p = toys::make(osc, {1.0, 0.0}, 20.0);
      p.state_groups = {grp, grp};
      AbsTolGroups g = AbsTolGroups::uniform(0.3);  // far looser than 1e-9: would change every step
      if (grp == StateGroup::Position) g.position_m = 1e-9;
      if (grp == StateGroup::Velocity) g.velocity_mps = 1e-9;
      if (grp == StateGroup::Propellant) g.propellant_kg = 1e-9;
      BOOST_REQUIRE(!g.is_uniform());
      const IntegrationResult a = fly(p, k, 1e-9, std::nullopt), b = fly(p, k, 1e-9, g);
      BOOST_TEST(a.y_final == b.y_final);
      BOOST_TEST(a.stats.steps == b.stats.steps);
      // …and the groups really reach the integrator: the loose value changes the run.
      const IntegrationResult c = fly(p, k, 0.3, std::nullopt);
      BOOST_TEST(c.stats.steps != b.stats.steps);
    }
}

BOOST_AUTO_TEST_CASE(mixed_groups_sit_between_their_uniform_extremes) {
  // One loose and one tight component: more work than all-loose, less than all-tight (the error
  // test is a weighted RMS norm over components, so each weight matters).
  const toys::Oscillator osc;
  Problem p = toys::make(osc, {1.0, 0.0}, 20.0);
  p.state_groups = {StateGroup::Position, StateGroup::Velocity};
  AbsTolGroups g = AbsTolGroups::uniform(1e-3);
  g.velocity_mps = 1e-12;
  for (IntegratorKind k : {IntegratorKind::Cvode, IntegratorKind::Erk}) {
    const long loose = fly(p, k, 1e-3, std::nullopt).stats.steps, tight = fly(p, k, 1e-12, std::nullopt).stats.steps;
    const long mixed = fly(p, k, 0.0, g).stats.steps;
    BOOST_TEST(loose < mixed);
    BOOST_TEST(mixed < tight);
  }
}

BOOST_AUTO_TEST_CASE(groups_without_state_groups_are_refused) {
  const toys::Oscillator osc;
  const Problem p = toys::make(osc, {1.0, 0.0}, 1.0);
  AbsTolGroups g;
  g.velocity_mps = 1e-3;
  BOOST_CHECK_THROW(fly(p, IntegratorKind::Cvode, 1e-8, g), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(vehicle_file_tolerances_are_read) {
  const std::string t = edit(kMinimal, "name: minimal\n",
                             "name: minimal\nsimulation:\n  rtol: 1e-7\n  atol:\n    position_m: 1e-4\n"
                             "    rate_radps: 1e-9\n");
  const Vehicle v = parse_vehicle_file(t, "t.yaml", ".").vehicle;
  BOOST_REQUIRE(v.sim.rtol.has_value());
  BOOST_TEST(*v.sim.rtol == 1e-7);
  BOOST_REQUIRE(v.sim.atol.has_value());
  BOOST_TEST(v.sim.atol->position_m == 1e-4);
  BOOST_TEST(v.sim.atol->rate_radps == 1e-9);
  BOOST_TEST(v.sim.atol->velocity_mps == AbsTolGroups{}.velocity_mps);  // not given: the default
  const Vehicle u = parse_vehicle_file(edit(kMinimal, "name: minimal\n", "name: minimal\nsimulation:\n  atol: 1e-5\n"),
                                       "t.yaml", ".").vehicle;
  BOOST_REQUIRE(u.sim.atol.has_value());
  BOOST_TEST((*u.sim.atol == AbsTolGroups::uniform(1e-5)));
}

BOOST_AUTO_TEST_CASE(bad_vehicle_file_tolerances_name_their_key_and_line) {
  const auto bad = [](const std::string& block, const std::string& at, std::initializer_list<std::string> parts) {
    const std::string t = edit(kMinimal, "name: minimal\n", "name: minimal\nsimulation:\n" + block);
    expect_error(t, line_of(t, at), parts);
  };
  bad("  rtol: 0.5\n", "rtol", {"simulation.rtol", "got 0.5", "relative tolerance"});
  bad("  atol: -1\n", "atol", {"simulation.atol", "absolute tolerance"});
  bad("  atol:\n    velocity_mps: 0\n", "velocity_mps", {"simulation.atol.velocity_mps", "absolute tolerance"});
  bad("  atol:\n    speed: 1e-3\n", "speed", {"simulation.atol.speed", "unknown key"});
}

BOOST_AUTO_TEST_CASE(command_line_overrides_preset_overrides_file) {
  Vehicle v = parse_vehicle_file(kMinimal, "t.yaml", ".").vehicle;
  v.sim.rtol = 1e-7;
  v.sim.atol = AbsTolGroups::uniform(1e-5);
  FlyOptions o;
  RunOptions r = run_options(o, v);  // the file
  BOOST_TEST(r.cvode.rtol == 1e-7);
  BOOST_TEST(r.erk.atol_groups->position_m == 1e-5);
  o.accuracy = "dispersion";  // the preset over the file
  r = run_options(o, v);
  const AccuracyPreset& d = *accuracy_preset("dispersion");
  BOOST_TEST(r.cvode.rtol == d.cvode_rtol);
  BOOST_TEST((*r.erk.atol_groups == d.erk_atol));
  o.atol = 1e-6;  // --atol over the preset: every component, no groups
  r = run_options(o, v);
  BOOST_TEST(r.cvode.atol == 1e-6);
  BOOST_TEST(!r.cvode.atol_groups.has_value());
  BOOST_TEST(r.erk.rtol == d.erk_rtol);  // the preset's rtol stays
  o.accuracy = "fast";
  BOOST_CHECK_THROW(run_options(o, v), InputError);
}

BOOST_AUTO_TEST_CASE(default_run_is_unchanged_by_the_new_paths) {
  // A vehicle without simulation.rtol/atol and no options: the historic defaults, scalar atol.
  const Vehicle v = parse_vehicle_file(kMinimal, "t.yaml", ".").vehicle;
  const RunOptions r = run_options(FlyOptions{}, v);
  BOOST_TEST(r.cvode.rtol == 1e-10);
  BOOST_TEST(r.cvode.atol == 1e-8);
  BOOST_TEST(!r.cvode.atol_groups.has_value());
}
