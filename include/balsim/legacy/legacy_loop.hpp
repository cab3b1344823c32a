// balsim — the 1983 BALSIM main loop as an integrator (`--integrator legacy`).
//
// Source: listing A1.5 of DRES SM 1081 (seed lines ~1330–2085: MAIN labels 1–5, the block
// 300–331, 202, 231–299; subroutine RUNK1 ~2295), read as docs/legacy.md
// explains; docs/legacy.md lists every behaviour reproduced and every one left out.
//
// It integrates the SAME right-hand side as the other integrators (SixDof), through
// legacy_block() and evaluate_pass() (legacy/legacy_pass.hpp), the way the loop does:
//   * RUNK1 stages: X = SX + C1/2, SX + C2/2, SX + C3, SX + (C1 + C4 + 2(C2 + C3))/6 with
//     C = XD·DELT; TIME += DELT/2 only before stages 2 and 4 (label 2), so the passes see
//     k1: t_n, k2: t_n (!), k3: t_n + h/2, k4: t_n + h/2 (!).
//   * the thrust/mass block (statements 300–331) runs only on the passes after KUTTA = 2
//     and 4; passes 1 and 3 reuse its values (propellant flow, mass, cg, inertia and its
//     rate, thrust force and moment); propellant is a state integrated with the frozen flow.
//   * the first pass (KUTTA = 4, GOTO 4) is at t = 0 with the block; α = β = 0 on it.
//   * DELT = DEL2 if LOMO (a stage with TIG ≤ TIME ≤ TIG + CTHRT·τ_last at the last KUTTA = 4
//     pass), else DEL1 (231–233); the first DELT is DEL1.
//   * statement 202 on every pass with s ≤ SGUID (also at s = 0): PD = QD = RD = VD = WD = 0,
//     UD = max(UD, 0), V = VO, W = WO.
//     A negative SGUID (launch.rail_length_m < 0) constrains no pass: the listing's "no launcher".
//   * with the listing switch wrap_phi (`physics: listing1983`) and an Euler-angle state,
//     PHI = AMOD(PHI, 6.28318531) on every pass (label 4); with negative_propellant the block
//     weighs the propellant state as it is, below zero too (legacy/listing_physics.hpp);
//     with multi_motor_simplifications the block carries FSMOT from block pass to block pass
//     (FrozenBlock::fsmot_left) and the Initial, Sample and Final rows carry the block's terms
//     (Record::held: OUTPU prints the last block pass's mass properties and thrust).
//   * after each full step (255–259): q̄, Mach and ALT maxima; end of shot (240–241); output
//     when TIME ≥ PTIME − 0.001·DELT, then PTIME += DELPT (250–251); the end appends a row (290).
// Records: Initial (the t = 0 row), Sample (each output row), Event — "ignition:<stage>" and
// "burnout:<stage>" at the block pass where the listing switches the stage, "rail_exit" at the
// first pass with s > SGUID (each with that pass's TIME and stage state), "apogee" at the full
// step of the largest ALT, "termination" at an altitude end — and Final (the appended row).
// Status: TerminalEvent ("termination") for the altitude end, Ok for the TSTOP end.
#pragma once

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"

namespace balsim {

/// The shot's summary as OUTAB prints it (SI units), and counts.
struct LegacyTotals {
  double range_x_m = 0.0;       ///< RANGE = final XI (F_I x, XIO included) [m]
  double flight_time_s = 0.0;   ///< FLTIM = final TIME [s]
  double apogee_m = 0.0;        ///< APOGE: largest ALT (above sea level) at full steps; starts at 0 [m]
  double apogee_time_s = 0.0;   ///< TAPOG [s]
  double max_mach = 0.0, max_mach_time_s = 0.0;     ///< XMMAX (full steps; time: balsim's addition)
  double max_qbar_pa = 0.0, max_qbar_time_s = 0.0;  ///< QBMAX [Pa]
  long rows = 0;                ///< the listing's output rows (IOUT): first, samples, appended end
  long steps = 0;
  long passes = 0;              ///< derivative evaluations (4 per step + the first)
};

/// Runs the loop for `sys` (vehicle: TSTOP, ALTST, SGUID, DELPT, DEL1, DEL2 unless `s`
/// overrides them). Throws InputError for a step or output interval that is not finite and
/// > 0; propagates model exceptions (OutOfModelRange) after recording what was computed.
IntegrationResult integrate_legacy(const SixDof& sys, const LegacySettings& s, const Recorder& rec,
                                   LegacyTotals* totals = nullptr);

}  // namespace balsim
