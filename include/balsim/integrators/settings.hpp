// balsim — integrator settings: plain structs with defaults (no SUNDIALS types here).
#pragma once

#include <optional>
#include <string>

namespace balsim {

/// The physical groups of a state vector, for per-component absolute tolerances
/// (dynamics/state_layout.hpp assigns them; docs/integrators.md, "Tolerances").
enum class StateGroup : unsigned char { Position, Velocity, Rate, Attitude, Propellant };

/// An absolute tolerance per state group, each in its group's SI unit. The error weight of
/// component i is 1/(rtol·|y_i| + atol_g(i)) (CVODE/ARKODE's), so atol_g is the size below
/// which a component of group g is controlled absolutely rather than relatively.
struct AbsTolGroups {
  double position_m = 1e-8;     ///< r_I [m]
  double velocity_mps = 1e-8;   ///< v_B [m/s]
  double rate_radps = 1e-8;     ///< ω_B [rad/s]
  double attitude = 1e-8;       ///< quaternion [-] or Euler / roll angles [rad]
  double propellant_kg = 1e-8;  ///< m_prop [kg]
  static constexpr AbsTolGroups uniform(double a) noexcept { return {a, a, a, a, a}; }
  constexpr double of(StateGroup g) const noexcept {
    switch (g) {
      case StateGroup::Position: return position_m;
      case StateGroup::Velocity: return velocity_mps;
      case StateGroup::Rate: return rate_radps;
      case StateGroup::Attitude: return attitude;
      case StateGroup::Propellant: return propellant_kg;
    }
    return attitude;
  }
  constexpr AbsTolGroups scaled(double f) const noexcept {
    return {position_m * f, velocity_mps * f, rate_radps * f, attitude * f, propellant_kg * f};
  }
  constexpr bool is_uniform() const noexcept {
    return position_m == velocity_mps && position_m == rate_radps && position_m == attitude &&
           position_m == propellant_kg;
  }
  bool operator==(const AbsTolGroups&) const = default;
};

/// The integrators; chosen by name through integrators/integrator.hpp.
enum class IntegratorKind { Cvode, Rk4, Legacy, Erk };

struct CvodeSettings {
  enum class Method { Adams, Bdf };
  Method method = Method::Adams;  ///< Adams + fixed-point iteration; BDF + dense linear solver
  double rtol = 1e-10;            ///< keeps position error ~1 mm on robot9 (see README)
  double atol = 1e-8;             ///< absolute tolerance, every component (SI units)
  /// Set → one absolute tolerance per state group (Problem::state_groups), replacing `atol`.
  /// Groups that are all equal are `atol` exactly (CVodeSStolerances: the same bits).
  std::optional<AbsTolGroups> atol_groups;
  long max_steps = 2000000;       ///< most steps between two outputs (samples, events, restarts): CVODE's mxstep
  double h_init = 0.0;            ///< 0 → CVODE's own estimate
  double h_max = 0.0;             ///< 0 → unlimited
  int max_order = 0;              ///< 0 → method default (Adams 12, BDF 5)
  /// Use SUNDIALS' own serial vector kernels instead of balsim's compiled-in ones
  /// (src/integrators/fast_nvector.hpp). Results are bit-identical either way; this exists
  /// for that test and for benchmarks.
  bool stock_vector_kernels = false;
  bool operator==(const CvodeSettings&) const = default;
};

/// SUNDIALS ARKODE ERKStep: an explicit embedded Runge–Kutta pair with error control
/// (integrators/erk_integrator.cpp, docs/integrators.md).
struct ErkSettings {
  /// The embedded table, by its ARKODE name without the prefix, lower case with dashes
  /// (erk_table_names(): e.g. "dormand-prince-7-4-5" = ARKODE_DORMAND_PRINCE_7_4_5: 7 stages,
  /// embedding order 4, order 5).
  std::string table = "dormand-prince-7-4-5";
  double rtol = 1e-10;       ///< relative tolerance
  double atol = 1e-8;        ///< absolute tolerance, every component (SI units)
  std::optional<AbsTolGroups> atol_groups;  ///< as CvodeSettings::atol_groups
  long max_steps = 2000000;  ///< most steps between two outputs
  double h_init = 0.0;       ///< 0 → ARKODE's own estimate
  double h_max = 0.0;        ///< 0 → unlimited
  /// ARKODE's step-size controller (docs/integrators.md, "ERK's step-size controller"); each
  /// value at its "ARKODE's default" setting leaves that call out. ERKStepSetAdaptivityMethod:
  /// -1 default (PID), 0 PID, 1 PI, 2 I, 3 explicit Gustafsson, 4 implicit Gustafsson, 5 ImEx
  /// Gustafsson, each with ARKODE's default parameters and the embedding's order.
  int adaptivity = -1;
  double safety = 0.0;            ///< ERKStepSetSafetyFactor, in (0, 1); 0 → default (0.96)
  double error_bias = 0.0;        ///< ERKStepSetErrorBias, ≥ 1; 0 → default (1.5)
  double max_growth = 0.0;        ///< ERKStepSetMaxGrowth, > 1; 0 → default (20)
  double max_efail_growth = 0.0;  ///< ERKStepSetMaxEFailGrowth, in (0, 1]; 0 → default (0.3)
  bool stock_vector_kernels = false;  ///< as CvodeSettings::stock_vector_kernels
  /// The event functions at a step's end from the rhs evaluation ERKStep makes there
  /// (Problem::shared_evaluation; exact, bit for bit). false: evaluated on their own.
  bool share_step_end = true;
  bool operator==(const ErkSettings&) const = default;
};

/// State events at the kinks of the model's piecewise-linear tables, for the adaptive
/// integrators (cvode, erk): each crossing ends the step and restarts the method there
/// (docs/integrators.md, "Mach-table kinks"). The model is unchanged; only where steps end is.
/// Fixed-step integrators ignore it (their steps are not error-controlled).
struct KinkSettings {
  bool mach = false;  ///< M − M_k = 0 at every Aerodynamics::mach_kinks() breakpoint
  bool operator==(const KinkSettings&) const = default;
};

struct Rk4Settings {
  double dt_burn = 0.002;  ///< DEL2: step while any motor burns [s]
  double dt_coast = 0.01;  ///< DEL1: step otherwise [s]
  /// Shorten steps so that they end exactly on each known-time discontinuity
  /// (and evaluate one-sided). Off → steps straddle them, as BALSIM did.
  bool align = true;
  bool operator==(const Rk4Settings&) const = default;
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
