// balsim — compare.json, compare.csv and the terminal table of `balsim compare`
// (include/balsim/legacy/legacy_compare.hpp).
#include <fmt/format.h>

#include <cmath>
#include <string_view>

#include "balsim/legacy/legacy_compare.hpp"

namespace balsim {

namespace {

const char* kMethod =
    "Every run flies the same vehicle with the same DEL2/DEL1 and output interval. The legacy error of each "
    "summary quantity (legacy - reference) is split into a telescoping sum of differences between runs that "
    "change one behaviour at a time: a1 = legacy - legacy_plume_every, a2 = legacy_plume_every - "
    "classic_unaligned, b = classic_unaligned - classic_aligned, c = classic_aligned - classic_interpolated, "
    "d = classic_interpolated - rk4_aligned, e = rk4_aligned - reference; the terms add up to the total "
    "exactly. Range and cross range are final row minus launch point for every run. Trajectory deviations "
    "are F_I position/velocity differences against the reference evaluated at each run's own output rows. "
    "docs/legacy.md section 4.";

}  // namespace

nlohmann::json comparison_json(const LegacyComparison& c) {
  using nlohmann::json;
  const auto& Q = compare_quantities();
  json j;
  j["vehicle"] = c.vehicle;
  j["steps"] = {{"dt_burn_s", c.dt_burn}, {"dt_coast_s", c.dt_coast}, {"sample_dt_s", c.sample_dt}};
  j["reference"] = {{"integrator", "cvode"}, {"method", "adams"}, {"rtol", c.ref_rtol}, {"atol", c.ref_atol}};
  json runs = json::object();
  const CompareRun& ref = c.runs.front();
  for (const CompareRun& r : c.runs) {
    json q = json::object(), d = json::object();
    for (std::size_t k = 0; k < kQuantityCount; ++k) {
      q[Q[k].key] = r.q[k];
      d[Q[k].key] = r.q[k] - ref.q[k];
    }
    runs[r.key] = {{"description", r.description},
                   {"status", r.status},
                   {"summary", q},
                   {"minus_reference", d},
                   {"steps", r.steps},
                   {"rhs_evals", r.rhs_evals},
                   {"max_position_deviation_m", r.max_dr_m},
                   {"max_position_deviation_t_s", r.max_dr_t_s},
                   {"max_velocity_deviation_mps", r.max_dv_mps},
                   {"max_velocity_deviation_t_s", r.max_dv_t_s}};
  }
  j["runs"] = runs;
  json att = json::object();
  const CompareRun& lg = c.run("legacy");
  for (std::size_t k = 0; k < kQuantityCount; ++k) {
    json a = {{"total_legacy_minus_reference", lg.q[k] - ref.q[k]}};
    double sum = 0.0;
    for (const auto& t : c.attribution) {
      a[t.key] = t.value[k];
      sum += t.value[k];
    }
    a["sum_of_terms"] = sum;
    att[Q[k].key] = a;
  }
  j["attribution"] = att;
  json terms = json::object();
  for (const auto& t : c.attribution) terms[t.key] = t.description;
  j["attribution_terms"] = terms;
  j["largest_trajectory_deviation"] = {{"position_m", lg.max_dr_m},
                                       {"position_t_s", lg.max_dr_t_s},
                                       {"velocity_mps", lg.max_dv_mps},
                                       {"velocity_t_s", lg.max_dv_t_s}};
  j["method"] = kMethod;
  j["warnings"] = c.warnings;
  return j;
}

std::string comparison_csv(const LegacyComparison& c) {
  std::string s =
      "t [s],legacy dx [m],legacy dy [m],legacy dz [m],legacy |dr| [m],legacy dvx [m/s],legacy dvy [m/s],"
      "legacy dvz [m/s],legacy |dv| [m/s],classic_unaligned |dr| [m],classic_unaligned |dv| [m/s]\n";
  for (const DeviationRow& d : c.deviations) {
    s += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},", d.t, d.dr.x(), d.dr.y(), d.dr.z(), d.dr.norm());
    s += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},", d.dv.x(), d.dv.y(), d.dv.z(), d.dv.norm());
    s += d.classic ? fmt::format("{:.17g},{:.17g}\n", d.dr_classic.norm(), d.dv_classic.norm()) : std::string(",\n");
  }
  return s;
}

std::string comparison_text(const LegacyComparison& c) {
  const auto& Q = compare_quantities();
  const CompareRun& ref = c.runs.front();
  const CompareRun& lg = c.run("legacy");
  std::string s = fmt::format("balsim compare: {} — DEL2 {:g} s, DEL1 {:g} s, output every {:g} s; reference CVODE "
                              "rtol {:g}\n\n",
                              c.vehicle, c.dt_burn, c.dt_coast, c.sample_dt, c.ref_rtol);
  s += fmt::format("  {:<17}{:>15}{:>15}{:>13}", "quantity", "reference", "legacy", "difference");
  for (const auto& t : c.attribution) s += fmt::format("{:>12}", std::string_view(t.key).substr(0, t.key.find('_')));
  s += "\n";
  for (std::size_t k = 0; k < kQuantityCount; ++k) {
    s += fmt::format("  {:<17}{:>15.6f}{:>15.6f}{:>13.4g}", Q[k].key, ref.q[k], lg.q[k], lg.q[k] - ref.q[k]);
    for (const auto& t : c.attribution) s += fmt::format("{:>12.3g}", t.value[k]);
    s += "\n";
  }
  s += "\n  terms:";
  for (const auto& t : c.attribution) s += "\n    " + t.key + ": " + t.description;
  s += "\n\n  largest deviation from the reference at the run's output rows (F_I):\n";
  for (const CompareRun& r : c.runs) {
    if (&r == &ref) continue;
    s += fmt::format("    {:<22}|dr| {:10.4g} m at {:8.3f} s   |dv| {:10.4g} m/s at {:8.3f} s   {} steps\n", r.key,
                     r.max_dr_m, r.max_dr_t_s, r.max_dv_mps, r.max_dv_t_s, r.steps);
  }
  for (const auto& w : c.warnings) s += "  warning: " + w + "\n";
  return s;
}

}  // namespace balsim
