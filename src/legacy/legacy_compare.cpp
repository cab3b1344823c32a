// balsim — the legacy comparison (include/balsim/legacy/legacy_compare.hpp, docs/legacy.md §4).
#include "balsim/legacy/legacy_compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "balsim/error.hpp"
#include "balsim/integrators/cvode_integrator.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim {

namespace {

CompareRun summarize(const std::string& key, const std::string& what, const Vehicle& v, const FlightResult& r) {
  CompareRun c;
  c.key = key;
  c.description = what;
  c.status = r.summary.status;
  const auto& s = r.summary;
  const auto& last = r.rows.back();
  c.q[kRange] = last[trajectory_column("x")] - v.launch.x0_m;  // the same convention for every run
  c.q[kCrossRange] = last[trajectory_column("y")] - v.launch.y0_m;
  c.q[kFlightTime] = s.flight_time_s;
  c.q[kApogee] = s.apogee_m;
  c.q[kApogeeTime] = s.apogee_time_s;
  c.q[kMaxMach] = s.max_mach;
  c.q[kMaxQbar] = s.max_qbar_pa;
  c.q[kImpactSpeed] = s.impact_speed_mps;
  c.steps = r.integration.stats.steps;
  c.rhs_evals = r.integration.stats.rhs_evals;
  return c;
}

/// The reference state at each of `times` (CVODE, stopping exactly at each as a time event;
/// the termination event is not terminal so that rows past the reference's end are covered).
class ReferenceAt {
 public:
  ReferenceAt(const SixDof& sys, std::vector<double> times, const CvodeSettings& cv) : sys_(sys) {
    std::sort(times.begin(), times.end());
    Problem p = make_problem(sys, 0.0);
    for (auto& e : p.state_events)
      if (e.name == "termination") e.terminal = false;
    p.t_end = times.empty() ? 0.0 : times.back();  // the latest row of any run (may pass TSTOP by h/2)
    static const std::string grid = "compare_grid";
    for (double t : times) p.time_events.push_back({t, grid, false, {}});
    const auto res = integrate_cvode(p, cv, [&](const Record& r) {
      if (r.kind == RecordKind::Event && r.event_name && *r.event_name == grid) {
        FlightPoint fp;
        Branch b;
        b.mode = r.mode;
        sys_.evaluate(r.t, r.y, b, fp);
        t_.push_back(r.t);
        r_.push_back(fp.r_I);
        v_.push_back(fp.v_I);
      }
    });
    if (res.status == Status::SolverFailure) throw std::runtime_error("compare: reference failed: " + res.message);
  }
  /// Reference position and velocity at t (a requested time, matched to a few ulps).
  bool at(double t, Vec3& r, Vec3& v) const {
    auto it = std::lower_bound(t_.begin(), t_.end(), t - 1e-9 * std::max(1.0, std::abs(t)));
    if (it == t_.end() || std::abs(*it - t) > 1e-9 * std::max(1.0, std::abs(t))) return false;
    const std::size_t i = static_cast<std::size_t>(it - t_.begin());
    r = r_[i];
    v = v_[i];
    return true;
  }

 private:
  const SixDof& sys_;
  std::vector<double> t_;
  std::vector<Vec3> r_, v_;
};

Vec3 row_vec(const std::vector<double>& row, const char* a, const char* b, const char* c) {
  return Vec3(row[trajectory_column(a)], row[trajectory_column(b)], row[trajectory_column(c)]);
}

}  // namespace

const std::array<QuantityInfo, kQuantityCount>& compare_quantities() {
  static const std::array<QuantityInfo, kQuantityCount> q = {{{"range_m", "m"},
                                                              {"cross_range_m", "m"},
                                                              {"flight_time_s", "s"},
                                                              {"apogee_m", "m"},
                                                              {"apogee_time_s", "s"},
                                                              {"max_mach", "-"},
                                                              {"max_qbar_pa", "Pa"},
                                                              {"impact_speed_mps", "m/s"}}};
  return q;
}

const CompareRun& LegacyComparison::run(const std::string& key) const {
  for (const auto& r : runs)
    if (r.key == key) return r;
  throw std::out_of_range("compare: no run " + key);
}

LegacyComparison compare_legacy(const SixDof& sys, const CompareOptions& o) {
  const Vehicle& v = sys.vehicle();
  LegacyComparison c;
  c.vehicle = v.name;
  c.dt_burn = o.dt_burn > 0.0 ? o.dt_burn : v.sim.dt_burn_s;
  c.dt_coast = o.dt_coast > 0.0 ? o.dt_coast : v.sim.dt_coast_s;
  c.sample_dt = o.sample_dt > 0.0 ? o.sample_dt : v.sim.sample_dt_s;
  c.ref_rtol = o.ref_rtol;
  c.ref_atol = o.ref_atol;
  if (!(c.dt_burn > 0.0) || !(c.dt_coast > 0.0) || !(c.sample_dt > 0.0))
    throw InputError("compare", "steps and sample interval must be > 0");

  RunOptions base;
  base.sample_dt = c.sample_dt;
  base.rk4 = {c.dt_burn, c.dt_coast, true};
  base.legacy.dt_burn = c.dt_burn;
  base.legacy.dt_coast = c.dt_coast;
  base.legacy.output_dt = c.sample_dt;
  base.cvode.rtol = o.ref_rtol;
  base.cvode.atol = o.ref_atol;

  struct Variant {
    const char* key;
    const char* what;
    RunOptions opt;
  };
  std::vector<Variant> vs;
  auto legacy = [&](auto edit) {
    RunOptions r = base;
    r.integrator = IntegratorKind::Legacy;
    edit(r.legacy);
    return r;
  };
  RunOptions ref = base;
  ref.integrator = IntegratorKind::Cvode;
  vs.push_back({"reference", "CVODE Adams, events located", ref});
  vs.push_back({"legacy", "the 1983 main loop", legacy([](LegacySettings&) {})});
  vs.push_back({"legacy_plume_every", "the loop, CDRAG = TCCD on every pass",
                legacy([](LegacySettings& l) { l.plume_drag_every_pass = true; })});
  vs.push_back({"classic_unaligned", "the loop's rhs, classic stage times, steps straddle",
                legacy([](LegacySettings& l) { l.stages = LegacySettings::Stages::Classic; })});
  vs.push_back({"classic_aligned", "… steps end on discontinuities (one-sided)", legacy([](LegacySettings& l) {
                  l.stages = LegacySettings::Stages::Classic;
                  l.align = true;
                })});
  vs.push_back({"classic_interpolated", "… and the end located inside the step", legacy([](LegacySettings& l) {
                  l.stages = LegacySettings::Stages::Classic;
                  l.align = true;
                  l.end = LegacySettings::End::Interpolated;
                })});
  RunOptions rk = base;
  rk.integrator = IntegratorKind::Rk4;
  vs.push_back({"rk4_aligned", "balsim RK4, aligned, events located", rk});
  rk.rk4.align = false;
  vs.push_back({"rk4_unaligned", "balsim RK4, steps straddle, events located", rk});

  std::vector<FlightResult> results;
  std::vector<double> times;
  for (const Variant& x : vs) {
    results.push_back(simulate(sys, x.opt));
    const FlightResult& r = results.back();
    c.runs.push_back(summarize(x.key, x.what, v, r));
    if (r.summary.failed())
      c.warnings.push_back(std::string(x.key) + ": " + r.summary.status + ": " + r.summary.message);
    for (std::size_t i = 0; i < r.rows.size(); ++i)
      if (is_grid_row(r.row_event[i])) times.push_back(r.rows[i][0]);
  }
  CvodeSettings cv = ref.cvode;
  const ReferenceAt refat(sys, times, cv);

  // Largest deviations of every run at its own rows; the history on the legacy grid.
  std::map<double, std::size_t> classic_rows;
  const FlightResult& cu = results[3];
  for (std::size_t i = 0; i < cu.rows.size(); ++i)
    if (is_grid_row(cu.row_event[i])) classic_rows[cu.rows[i][0]] = i;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const FlightResult& r = results[k];
    CompareRun& run = c.runs[k];
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      if (!is_grid_row(r.row_event[i])) continue;
      const double t = r.rows[i][0];
      Vec3 rr, vr;
      if (!refat.at(t, rr, vr)) continue;
      const Vec3 dr = row_vec(r.rows[i], "x", "y", "z") - rr, dv = row_vec(r.rows[i], "vx", "vy", "vz") - vr;
      if (dr.norm() > run.max_dr_m) { run.max_dr_m = dr.norm(); run.max_dr_t_s = t; }
      if (dv.norm() > run.max_dv_mps) { run.max_dv_mps = dv.norm(); run.max_dv_t_s = t; }
      if (k != 1) continue;
      DeviationRow d;
      d.t = t;
      d.dr = dr;
      d.dv = dv;
      if (auto it = classic_rows.find(t); it != classic_rows.end()) {
        d.classic = true;
        d.dr_classic = row_vec(cu.rows[it->second], "x", "y", "z") - rr;
        d.dv_classic = row_vec(cu.rows[it->second], "vx", "vy", "vz") - vr;
      }
      c.deviations.push_back(d);
    }
  }

  const auto term = [&](const char* key, const char* what, const char* a, const char* b) {
    AttributionTerm t{key, what, {}};
    for (std::size_t q = 0; q < kQuantityCount; ++q) t.value[q] = c.run(a).q[q] - c.run(b).q[q];
    c.attribution.push_back(t);
  };
  term("a1_plume_drag_pattern", "CDRAG = TCCD only on the block passes", "legacy", "legacy_plume_every");
  term("a2_stage_times", "TIME pattern and frozen thrust/mass block", "legacy_plume_every", "classic_unaligned");
  term("b_straddled_discontinuities", "steps straddling ignition, burnout, breakpoints", "classic_unaligned",
       "classic_aligned");
  term("c_end_of_shot_test", "extrapolated end (240-241) vs a located crossing", "classic_aligned",
       "classic_interpolated");
  term("d_listing_details", "U0+0.0001, 202 per pass, first-pass alpha, ATAN, 402, LOMO, full-step maxima",
       "classic_interpolated", "rk4_aligned");
  term("e_rk4_truncation", "balsim RK4 (aligned) at these steps vs the reference", "rk4_aligned", "reference");
  return c;
}

}  // namespace balsim
