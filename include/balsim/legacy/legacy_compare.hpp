// balsim — `balsim compare`: the legacy loop against classic RK4 at the same steps and a tight
// CVODE reference, with an attribution of the legacy error (docs/legacy.md §4).
//
// Runs (all on the same SixDof, through simulate()):
//   reference            CVODE Adams, rtol 1e-12 (events located, interpolation-free)
//   legacy               the 1983 loop (LegacySettings defaults)
//   legacy_plume_every   the loop with CDRAG = TCCD on every pass
//   classic_unaligned    the loop's per-pass right-hand side, classic stage times, steps straddle
//   classic_aligned      … steps end on every discontinuity, one-sided evaluation
//   classic_interpolated … and the end located inside the step instead of extrapolated
//   rk4_aligned          balsim's RK4 (integrate_rk4, aligned) at DEL2/DEL1
//   rk4_unaligned        balsim's RK4, steps straddling (information only)
// Attribution of every summary quantity Q, a telescoping sum (exactly Q_legacy − Q_ref):
//   a1 plume-drag pattern       legacy − legacy_plume_every
//   a2 stage times, frozen block legacy_plume_every − classic_unaligned
//   b  straddled discontinuities classic_unaligned − classic_aligned
//   c  end-of-shot test          classic_aligned − classic_interpolated
//   d  listing details           classic_interpolated − rk4_aligned (U0 + 0.0001, statement 202
//                                per pass, first-pass α = 0, ATAN, TCCL/TCCP unused, statement
//                                402, LOMO step rule, maxima sampled at full steps)
//   e  RK4 truncation            rk4_aligned − reference
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "balsim/dynamics/six_dof.hpp"

namespace balsim {

struct CompareOptions {
  double dt_burn = 0.0, dt_coast = 0.0, sample_dt = 0.0;  ///< ≤ 0 → the vehicle file's
  double ref_rtol = 1e-12, ref_atol = 1e-10;              ///< the CVODE reference
};

/// The compared summary quantities, in this order.
enum CompareQuantity : std::size_t {
  kRange, kCrossRange, kFlightTime, kApogee, kApogeeTime, kMaxMach, kMaxQbar, kImpactSpeed, kQuantityCount
};
struct QuantityInfo {
  const char* key;
  const char* unit;
};
const std::array<QuantityInfo, kQuantityCount>& compare_quantities();

struct CompareRun {
  std::string key, description;
  std::string status;
  std::array<double, kQuantityCount> q{};  ///< range and cross range: final row − launch point
  long steps = 0, rhs_evals = 0;
  /// Largest |Δr| and |Δv| (F_I) against the reference at this run's own output rows.
  double max_dr_m = 0.0, max_dr_t_s = 0.0, max_dv_mps = 0.0, max_dv_t_s = 0.0;
};

struct AttributionTerm {
  std::string key, description;
  std::array<double, kQuantityCount> value{};
};

/// Position/velocity differences (F_I, run − reference) at one row of the legacy output grid.
struct DeviationRow {
  double t = 0.0;
  Vec3 dr = Vec3::Zero(), dv = Vec3::Zero();
  bool classic = false;   ///< classic_unaligned has a row at the same time
  Vec3 dr_classic = Vec3::Zero(), dv_classic = Vec3::Zero();
};

struct LegacyComparison {
  std::string vehicle;
  double dt_burn = 0.0, dt_coast = 0.0, sample_dt = 0.0, ref_rtol = 0.0, ref_atol = 0.0;
  std::vector<CompareRun> runs;  ///< runs[0] is the reference, runs[1] the legacy loop
  std::vector<AttributionTerm> attribution;  ///< a1, a2, b, c, d, e
  std::vector<DeviationRow> deviations;      ///< on the legacy output grid
  std::vector<std::string> warnings;
  const CompareRun& run(const std::string& key) const;
};

/// Runs everything (InputError for bad options; a run that fails keeps status
/// "solver_failure" and its quantities at the last good state).
LegacyComparison compare_legacy(const SixDof& sys, const CompareOptions& o);

nlohmann::json comparison_json(const LegacyComparison& c);
std::string comparison_csv(const LegacyComparison& c);   ///< the deviation time histories
std::string comparison_text(const LegacyComparison& c);  ///< for the terminal

}  // namespace balsim
