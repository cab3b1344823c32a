// balsim — integrator settings: plain structs with defaults (no SUNDIALS types here).
#pragma once

namespace balsim {

enum class IntegratorKind { Cvode, Rk4, Legacy };

struct CvodeSettings {
  enum class Method { Adams, Bdf };
  Method method = Method::Adams;  ///< Adams + fixed-point iteration; BDF + dense linear solver
  double rtol = 1e-10;            ///< keeps position error ~1 mm on robot9 (see README)
  double atol = 1e-8;             ///< absolute tolerance, every component (SI units)
  long max_steps = 2000000;       ///< most steps between two outputs (samples, events, restarts): CVODE's mxstep
  double h_init = 0.0;            ///< 0 → CVODE's own estimate
  double h_max = 0.0;             ///< 0 → unlimited
  int max_order = 0;              ///< 0 → method default (Adams 12, BDF 5)
  /// Use SUNDIALS' own serial vector kernels instead of balsim's compiled-in ones
  /// (src/integrators/fast_nvector.hpp). Results are bit-identical either way; this exists
  /// for that test and for benchmarks.
  bool stock_vector_kernels = false;
};

struct Rk4Settings {
  double dt_burn = 0.002;  ///< DEL2: step while any motor burns [s]
  double dt_coast = 0.01;  ///< DEL1: step otherwise [s]
  /// Shorten steps so that they end exactly on each known-time discontinuity
  /// (and evaluate one-sided). Off → steps straddle them, as BALSIM did.
  bool align = true;
};

/// The 1983 main loop (legacy/legacy_loop.hpp, docs/legacy.md). Fields ≤ 0 take the
/// vehicle file's value. The defaults reproduce the listing; the other choices exist for
/// `balsim compare`, which varies one behaviour at a time.
struct LegacySettings {
  double dt_burn = 0.0;    ///< DEL2 [s]
  double dt_coast = 0.0;   ///< DEL1 [s]
  double output_dt = 0.0;  ///< DELPT [s]
  /// Listing: TIME advanced before stages 2 and 4, block values reused on passes 1 and 3.
  /// Classic: every pass at its proper stage time with a fresh block (classic RK4 of the
  /// same per-pass right-hand side).
  enum class Stages { Listing, Classic };
  Stages stages = Stages::Listing;
  /// Classic only: steps end exactly on ignition, burnout and thrust-table breakpoints and
  /// are evaluated one-sided (as Rk4Settings::align); the step after t uses DEL2 while a
  /// motor burns on it.
  bool align = false;
  /// Extrapolated: statements 240–241 (end at the full step where ż > 0 and
  /// −z − ALTST − ż·DELT/2 ≤ 0, or TIME ≥ TSTOP − DELT/2). Interpolated: the height
  /// crossing is located inside the step (partial steps), the last step ends on TSTOP.
  enum class End { Extrapolated, Interpolated };
  End end = End::Extrapolated;
  bool u0_offset = true;   ///< U = UO + 0.0001 ft/s (listing, initial conditions)
  /// CDRAG = TCCD on every pass instead of only on the block passes (`balsim compare` uses it
  /// to separate that O(1) effect from the stage-time pattern).
  bool plume_drag_every_pass = false;
};

}  // namespace balsim
