// balsim — one derivative pass of the 1983 main loop, composed from SixDof (docs/legacy.md §1).
//
// The listing (DRES SM 1081, A1.5) runs its thrust/mass block (statements 300–331) only on the
// passes after KUTTA = 2 and 4 (`GOTO (390,300,390,300), KUTTA`) and reuses the block's values
// on passes 1 and 3. `legacy_block()` is that block at (t, y); `evaluate_pass()` is one pass
// with a block's values: SixDof::evaluate with SuppliedTerms (mass, thrust and flows of the
// block; CDRAG = TCCD on block passes only, 1.0 otherwise; TCCL, TCCP unused; α = ATAN(W/U),
// statement 912, or α = β = 0 on the very first pass, 913; the non-rolling formulation as
// printed, statement 402). SI units.
#pragma once

#include <array>
#include <limits>

#include "balsim/dynamics/six_dof.hpp"

namespace balsim {

/// What the 1983 main loop computes only in its thrust/mass block (listing statements 300–331,
/// seed ~1419–1684) and then reuses on the next pass: thrust forces and moments, propellant
/// flow, mass, cg, inertia tensor and its rate.
struct FrozenBlock {
  double t = 0.0;                ///< TIME of the block pass [s]
  MassProperties mass;           ///< from the propellant of the block pass's state
  /// The inputs `mass` was computed from: WTS and WTSD per stage (see the second legacy_block).
  std::array<double, kMaxStages> weighed_propellant_kg{}, weighed_flow_kgps{};
  std::array<double, kMaxStages> weighed_fsmot{};  ///< the listing's FSMOT per stage (multi-motor switch)
  /// Multi-motor switch: the FSMOT this block pass left for the next (a static of MAIN, carried
  /// from block pass to block pass; NaN before the first pass: loop 500's, the last stage's).
  double fsmot_left = std::numeric_limits<double>::quiet_NaN();
  bool weighed = false;          ///< `mass` was computed from the two arrays above
  ThrustOutput thrust;           ///< about mass.cg_R; plume factors unused (see plume_drag)
  std::array<double, kMaxStages> flow_kgps{};  ///< WTSD, frozen until the next block pass
  std::array<bool, kMaxStages> on{};           ///< stage "on": TIG ≤ TIME ≤ TIG + CTHRT·τ_last (304)
  bool motor_on = false;         ///< LOMO: any stage on (picks DEL2 at the next full step)
  double plume_drag = 1.0;       ///< CDRAG = TCCD of the last stage on in list order (304)
};

/// Per-pass switches of a legacy-loop evaluation.
struct LegacyPass {
  const FrozenBlock* block = nullptr;  ///< required: the values of the last block pass
  bool first_pass = false;  ///< IPASS = 0: α = β = α_fin = 0 (statements 913–914)
  bool block_pass = false;  ///< the block ran on this pass: CDRAG = TCCD, else 1 (seed ~1399)
  /// false: fp without the output-only Euler angles, acceleration and rail distance
  /// (SuppliedTerms::outputs); the loop reads none of them, its rows are evaluated afresh.
  bool outputs = true;
};

/// The thrust/mass block at (t, y): flows and thrust on branch `t_branch` (NaN → t) at t,
/// mass properties from y's propellant (statements 300–331).
FrozenBlock legacy_block(const SixDof& sys, double t, ConstVec y,
                         double t_branch = std::numeric_limits<double>::quiet_NaN());
/// The same into `b`, which holds the previous block of the same SixDof: when the propellant
/// and the flows are bit for bit those of `b`, its mass properties (a function of exactly
/// those) are kept instead of recomputed — the coast, where nothing flows. Same result as
/// `b = legacy_block(sys, t, y, t_branch)`, except that with the multi-motor switch FSMOT
/// starts from `b.fsmot_left`, the value the previous block pass left (the listing's carry).
void legacy_block(const SixDof& sys, double t, ConstVec y, double t_branch, FrozenBlock& b);

/// One pass at (t, y) on `branch` with `pass.block`'s values; fills fp and ydot (if non-empty).
/// `pass.block` must not be null (std::invalid_argument).
void evaluate_pass(const SixDof& sys, double t, ConstVec y, const Branch& branch, FlightPoint& fp,
                   Vec ydot, const LegacyPass& pass);

}  // namespace balsim
