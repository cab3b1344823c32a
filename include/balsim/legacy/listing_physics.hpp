// balsim — the listing's physics switches (`physics: listing1983`, `--physics listing1983`).
//
// balsim's physics is the report's, corrected (docs/legacy.md §2). The 1983 listing (DRES SM 1081,
// A1.5) differs from it in the behaviours below; each is one named switch here, off by default,
// all on with ListingPhysics::all(). Seed line numbers are lines of the report's text (listing
// A1.5); docs/legacy.md §5 lists the measured effect of each. Where a switch acts:
//   * the data switches (five_digit_constants, imperial_atmosphere's gravity) are applied to the
//     Vehicle once, by apply_listing1983() (legacy/listing1983.hpp);
//   * the model switches are read by the models built from the Vehicle (Atmosphere, Wind,
//     Aerodynamics, Propulsion) and by the legacy loop.
#pragma once

namespace balsim {

struct ListingPhysics {
  /// `DTH=DTHR(I)…`, `ATH=ATHR(I)…`, `CFY(I)=-CDTH*SATH*SPTH-SDTH*CPTH` (seed 1237–1248): the
  /// listing gives DTHR the role of δ_TH and ATHR that of θ_TH in (A2,4), the reverse of
  /// Appendix 2's (PTHR, DTHR, ATHR) ↔ (φ, θ, δ). On: a stage's theta and delta swap roles.
  bool thrust_angles_swapped = false;
  /// ATMOS `PN = PN*(1.+DT/100.)` (seed 2325): the pressure is scaled by the temperature
  /// deviation; the pressure column is not used.
  bool pressure_by_temperature_deviation = false;
  /// `CFL(I) = TORQL(I)*CFX(I)`, `EML = EML + THR*CFL(I)` (seed 1250, 1490): the roll moment of
  /// thrust is the nozzle torque term (A2,5a) only; the thrust point's arm (A2,9a) is missing.
  bool no_thrust_offset_roll = false;
  /// ATMOS constants (seed 2318–2333): RE = 20855531 ft, RHO = 6.75976E-6·PN/TK (slug/ft³),
  /// VS = 65.7688·√TK (ft/s), G = 32.1741·R² (ft/s²) instead of (2.9,3–6)'s SI constants.
  bool imperial_atmosphere = false;
  /// `DATA CNVRG, CNVGR, GRVO /57.296, 0.017453, 32.174/` (seed 1144): the input angles and
  /// rates (×CNVGR), the per-degree coefficients in QSVRF, FAY, FAZ, CYFIA (×CNVRG) and the
  /// weight → mass conversion (/GRVO) use the five-digit constants.
  bool five_digit_constants = false;
  /// `AL = CLP*P*QSVRF + CLDA*DELTF*QSREF*B - …` (seed 1708): the pseudo-fin force DDFAY, DDFAZ
  /// has pitch and yaw arms (CPFIN − XCGT) only, no roll moment about an off-axis cg.
  bool no_fin_roll_arm = false;
  /// `CALL RUNK1(KUTTA, DELT, WTS(I), WTSD(I), J)` with WTSD from the thrust table (seed 1357,
  /// 1483): the propellant keeps flowing while the table gives thrust and may go negative;
  /// balsim stops the flow at exhaustion and weighs max(0, propellant).
  bool negative_propellant = false;
  /// `PHI = AMOD(PHI, 6.28318531)` (seed 1360) on every pass (Euler attitude, legacy loop).
  bool wrap_phi = false;
  /// INTEQ (seed 2343–2362): the Mach, wind and atmosphere-deviation tables are extrapolated
  /// linearly beyond both ends (balsim holds the end values).
  bool table_extrapolation = false;

  /// INTPL `IF((X-TX(I))*(X-TX(I+1))-0.0001) 2, 2, 1` (thrust table, seed ~2385–2445): the
  /// first segment J with (τ − τ_J)(τ − τ_J+1) ≤ 1e-4 s² is used, so for up to 1e-4/Δτ seconds
  /// after a breakpoint the thrust is the previous segment extrapolated (4 ms after a 25 ms
  /// segment); no segment → the last one.
  bool intpl_bracket_tolerance = false;
  /// `IF(TIME-TIG(I)-TTHRT(L,K)*CTHRT(K)) 304, 304, 301` (seed ~1475): a stage still burns at
  /// TIME = burnout exactly, with the thrust and flow of the table's last point (balsim: the
  /// right limit, no thrust).
  bool burnout_inclusive = false;
  /// The listing's mass sums for stages of 2 and 3 motors (statements 500–519, 301–320, seed
  /// ~1255–1290, ~1540–1575): no product of inertia (and no y, z cg moment) from a stage with
  /// NMOT ≠ 1 — balsim's mirrored pair has I_yz = −Σ m y z ≠ 0 —, and
  /// `FSMOT = FLOAT(1+NMOT(I)/2)/FLOAT(NMOT(I))` recomputed only for burning stages: a stage
  /// that is not burning is summed with the FSMOT of the last stage that burned before it
  /// (in this pass, in stage order, else in an earlier pass; at the start, the last stage's):
  /// the legacy loop carries it from block pass to block pass (Propulsion::listing_fsmot_pass),
  /// the rhs of the other integrators approximates it from TIME (Propulsion::listing_fsmot).
  bool multi_motor_simplifications = false;
  /// NALTA = 1 (MAIN, statements 501–504, seed ~1310–1320): the single row is the absolute
  /// temperature and pressure at ALTO, applied as constant factors RHFCT = PRES(1)·TK/(PP·TMPR(1))
  /// on the density and VSFCT = √(TMPR(1)/TK) on the speed of sound, with TK, PP of ATMOS at
  /// ALTO; the deviation table is not read (ATMOS `IF(N.LE.1) GOTO 3`).
  bool nalta1_factors = false;
  static constexpr ListingPhysics all() {
    return {true, true, true, true, true, true, true, true, true, true, true, true, true};
  }
  constexpr bool any() const {
    return thrust_angles_swapped || pressure_by_temperature_deviation || no_thrust_offset_roll ||
           imperial_atmosphere || five_digit_constants || no_fin_roll_arm || negative_propellant ||
           wrap_phi || table_extrapolation || intpl_bracket_tolerance || burnout_inclusive ||
           multi_motor_simplifications || nalta1_factors;
  }
  constexpr bool operator==(const ListingPhysics&) const = default;
};

}  // namespace balsim
