// balsim — integrator settings: plain structs with defaults (no SUNDIALS types here).
#pragma once

namespace balsim {

enum class IntegratorKind { Cvode, Rk4, Legacy };

struct CvodeSettings {
  enum class Method { Adams, Bdf };
  Method method = Method::Adams;  ///< Adams + fixed-point iteration; BDF + dense linear solver
  double rtol = 1e-10;            ///< keeps position error ~1 mm on robot9 (see README)
  double atol = 1e-8;             ///< absolute tolerance, every component (SI units)
  long max_steps = 2000000;       ///< CVodeSetMaxNumSteps, per call
  double h_init = 0.0;            ///< 0 → CVODE's own estimate
  double h_max = 0.0;             ///< 0 → unlimited
  int max_order = 0;              ///< 0 → method default (Adams 12, BDF 5)
};

struct Rk4Settings {
  double dt_burn = 0.002;  ///< DEL2: step while any motor burns [s]
  double dt_coast = 0.01;  ///< DEL1: step otherwise [s]
  /// Shorten steps so that they end exactly on each known-time discontinuity
  /// (and evaluate one-sided). Off → steps straddle them, as BALSIM did.
  bool align = true;
};

}  // namespace balsim
