// The `--accuracy` presets (balsim/integrators/accuracy.hpp) keep their stated errors on every
// shipped vehicle, for both adaptive integrators, against a tight reference: CVODE Adams at
// rtol = atol = 1e-13 on every component. The reference's own error (its largest position
// difference from a rerun at rtol = atol = 1e-14 on the output grid: 0.24 / 0.03 / 0.28 µm for
// robot9 / mk66 / crv7_bats, docs/integrators.md) is far below the smallest claim (0.05 mm), so a
// preset that passes here meets its claim up to that amount.
#define BOOST_TEST_MODULE accuracy_presets
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include "balsim/balsim.hpp"
#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/simulation.hpp"

using namespace balsim;

namespace {

/// Largest |r_I − r_I,ref| over the output grid rows (sample rows at the same times).
double max_position_error(const FlightResult& a, const FlightResult& ref) {
  const std::size_t ct = trajectory_column("t"), cx = trajectory_column("x"), cy = trajectory_column("y"),
                    cz = trajectory_column("z");
  std::vector<const std::vector<double>*> ga, gr;
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    if (a.row_event[i].empty()) ga.push_back(&a.rows[i]);
  for (std::size_t i = 0; i < ref.rows.size(); ++i)
    if (ref.row_event[i].empty()) gr.push_back(&ref.rows[i]);
  BOOST_REQUIRE(ga.size() > 100);  // a real flight at 0.1-s samples
  double e = 0.0;
  std::size_t n = 0;
  for (; n < ga.size() && n < gr.size() && (*ga[n])[ct] == (*gr[n])[ct]; ++n)
    e = std::max(e, std::hypot((*ga[n])[cx] - (*gr[n])[cx], (*ga[n])[cy] - (*gr[n])[cy], (*ga[n])[cz] - (*gr[n])[cz]));
  BOOST_REQUIRE(n + 2 >= std::min(ga.size(), gr.size()));  // compared (nearly) the whole grid
  return e;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_preset_meets_its_claim_on_every_shipped_vehicle) {
  for (const char* name : {"robot9", "mk66", "crv7_bats"}) {
    const Vehicle v = load_vehicle_file(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml").vehicle;
    const SixDof sys(v);
    RunOptions ro;
    ro.cvode.rtol = 1e-13;
    ro.cvode.atol = 1e-13;
    const FlightResult ref = simulate(sys, ro);
    BOOST_REQUIRE_EQUAL(ref.summary.status, "ok");
    for (const AccuracyPreset& a : accuracy_presets())
      for (IntegratorKind k : {IntegratorKind::Cvode, IntegratorKind::Erk}) {
        RunOptions o;
        o.integrator = k;
        apply_accuracy(a, o.cvode, o.erk);
        const FlightResult r = simulate(sys, o);
        BOOST_REQUIRE_EQUAL(r.summary.status, "ok");
        const double impact = std::hypot(r.summary.range_m - ref.summary.range_m,
                                         r.summary.cross_range_m - ref.summary.cross_range_m);
        const double err = a.impact_only ? impact : max_position_error(r, ref);
        BOOST_TEST_MESSAGE(name << " " << a.name << " " << integrator_name(k) << ": error " << err << " m");
        BOOST_TEST(err <= a.max_error_m, name << " " << a.name << " " << integrator_name(k) << ": " << err
                                              << " m > " << a.max_error_m << " m");
      }
  }
}

BOOST_AUTO_TEST_CASE(reference_preset_is_cvodes_default_exactly) {
  // `--accuracy reference` with cvode must be today's default run, bit for bit (CvodeSettings).
  CvodeSettings c;
  ErkSettings e;
  apply_accuracy(*accuracy_preset("reference"), c, e);
  BOOST_TEST(c.rtol == CvodeSettings{}.rtol);
  BOOST_TEST(c.atol == CvodeSettings{}.atol);
  BOOST_REQUIRE(c.atol_groups.has_value());
  BOOST_TEST(c.atol_groups->is_uniform());
}

BOOST_AUTO_TEST_CASE(presets_are_ordered_and_named) {
  BOOST_TEST(accuracy_names() == "dispersion | reference | extreme");
  BOOST_TEST(accuracy_preset("nonsense") == nullptr);
  double prev = 1e300;
  for (const AccuracyPreset& a : accuracy_presets()) {
    BOOST_TEST(a.max_error_m < prev);  // each tighter than the one before
    prev = a.max_error_m;
  }
}

BOOST_AUTO_TEST_CASE(dispersion_preset_selects_cash_karp_unless_a_table_is_given) {
  // docs/integrators.md, "The table at the 1-m level": Cash–Karp 5(4) is the cheapest ERK
  // table at the dispersion level on every shipped vehicle, so the preset selects it; the
  // other presets keep ErkSettings' default (Dormand–Prince, the cheapest at ≤ 1 mm), and an
  // explicit --erk-table wins over any preset. (The claim test above flies the preset's table.)
  const std::string cash_karp = "cash-karp-6-4-5";
  BOOST_TEST(ErkSettings{}.table != cash_karp);  // else this test would prove nothing
  for (const AccuracyPreset& a : accuracy_presets()) {
    CvodeSettings c;
    ErkSettings e;
    apply_accuracy(a, c, e);
    BOOST_TEST(e.table == (std::string(a.name) == "dispersion" ? cash_karp : ErkSettings{}.table), a.name);
  }
  const Vehicle v = load_vehicle_file(std::string(BALSIM_SOURCE_DIR) + "/vehicles/mk66.yaml").vehicle;
  FlyOptions o;
  o.integrator = "erk";
  o.accuracy = "dispersion";
  BOOST_TEST(run_options(o, v).erk.table == cash_karp);
  o.erk_table = "dormand-prince-7-4-5";  // --erk-table over the preset
  BOOST_TEST(run_options(o, v).erk.table == "dormand-prince-7-4-5");
  o.erk_table.clear();
  o.accuracy = "reference";
  BOOST_TEST(run_options(o, v).erk.table == ErkSettings{}.table);
}
