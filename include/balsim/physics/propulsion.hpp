// balsim — rocket motor thrust, propellant flow and thrust forces/moments in F_B.
//
// Model: DRES SM 1081 §2.5 (2.5,4), §2.6 (2.6,1a–c), Appendix 2 (A2,1)–(A2,9), A1.2 items
// 46–70, listing statements 300–331. Units SI: s, N, kg, kg/s, m, N·m.
//
// Conventions (every motor of stage i, motor type k = stage.motor_type):
//   * Table time τ = (t − t_ig)/CTHRT. Thrust per motor T = CTHR · T_table(τ), T_table
//     piecewise linear, starting at τ = 0. The stage burns for t_ig ≤ t < t_bo with the
//     burnout time t_bo = t_ig + CTHRT · τ_last; a failed stage never burns.
//   * Propellant flow per motor ṁ = T_table(τ)/(Isp · g0 · CTHRT), g0 = kIspG0 (2.5,4), as
//     in the listing (statement after 304, OCR-corrected: WTSD = −THR/(CTHR·SPIMP·CTHRT)).
//     The propellant consumed over the burn, ∫ṁ dt = ∫T_table dτ/(Isp g0), is therefore
//     independent of CTHR and CTHRT: CTHR is an off-nominal thrust factor at NOMINAL
//     propellant consumption (the delivered specific impulse is CTHR·Isp), CTHRT stretches
//     the burn at the same total propellant.
//   * Never negative propellant: if ∫T_table dτ/(Isp g0) exceeds the loaded propellant,
//     flow stops at the exhaustion time t_ex (the exact root of the piecewise-quadratic
//     cumulative consumption) while the thrust keeps following the table to t_bo; if it is
//     smaller, the remainder stays in the motor after burnout. warnings() lists every motor
//     type for which the two disagree by more than 1 %.
//   * "flow" is always the positive consumption rate: d(propellant)/dt = −flow.
//
// One-sided evaluation: every function taking (t_branch, t) chooses the on/off state, the
// table segment and the exhaustion state from t_branch and evaluates that linear piece at t
// (also slightly outside the piece). The integrator passes the midpoint of the current
// interval between two discontinuity_times() as t_branch, so that an evaluation at the
// interval's end sees the left limit. A t_branch exactly on a discontinuity gets the piece
// to its right; t_branch = NaN means t_branch = t (Branch::select).
//
// Forces and moments (evaluate): per motor F_B = T e_B (A2,4); about the cg
//   M_B = r_B × F_B + TORQL · T · e_B,   r_B = L_RB (p_thrust,R − cg_R), L_RB = diag(−1, 1, −1),
// i.e. (A2,6)–(A2,9) as an exact cross product plus (A2,5). This INCLUDES the roll moment
// from thrust offset (A2,9a) that the listing drops (it has only TORQL in L), and lateral
// thrust and thrust moments for every motor count (the listing has them only for 1-motor
// stages, where its CFY/CFZ/CFM/CFN apply).
//
// Everything is computed in the constructor; the query functions allocate nothing (except
// discontinuity_times() and the constructor) and the object is immutable.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "balsim/physics/no_init.hpp"
#include <vector>

#include <Eigen/Core>

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/motor_layout.hpp"

namespace balsim {

/// One stage at one time: totals over the stage's motors.
struct StageState {
  double thrust_N = 0.0;   ///< Σ motors CTHR·T_table(τ) [N]
  double flow_kgps = 0.0;  ///< Σ motors propellant consumption rate (≥ 0) [kg/s]
  bool burning = false;    ///< t_ig ≤ t_branch < t_bo and not failed
};

struct ThrustOutput {
  ThrustOutput() = default;
  explicit ThrustOutput(NoInit) : force_B(), moment_B() {}  ///< Eigen members uninitialised (no_init.hpp)
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();   ///< (X_T, Y_T, Z_T) (A2,4) [N]
  Eigen::Vector3d moment_B = Eigen::Vector3d::Zero();  ///< (L_T, M_T, N_T) about the cg (2.6,1) [N·m]
  double thrust_N = 0.0;     ///< Σ |T| over burning motors [N]
  bool any_burning = false;
  /// TCCD, TCCL, TCCP of the most recently ignited burning stage (ties: the last listed);
  /// 1 when nothing burns.
  double plume_drag = 1.0, plume_normal = 1.0, plume_cp = 1.0;
};

/// One stage's reading of its thrust table on a branch at t (Propulsion::read()): what flows()
/// and evaluate() both need, so that the rhs searches each table once.
struct StageReading {
  double table_N = 0.0;  ///< T_table on the branch's linear piece, evaluated at t [N] (one motor, before CTHR)
  bool on = false;       ///< burning on the branch (t_ig ≤ t_branch < t_bo, not failed)
  bool flowing = false;  ///< propellant still flowing on the branch (t_branch < t_ex)
};

/// A thrust table (x: table time τ [s], y: thrust [N]) cut in place at τ_c = f·τ_last, the
/// thrust interpolated there: the points before τ_c and the point at τ_c, within the storage the
/// table has (Stage::burn_fraction, an early burnout). 0 < f ≤ 1; f = 1 leaves the table as it is.
void cut_thrust_table(std::vector<double>& x, std::vector<double>& y, double f);

class Propulsion {
 public:
  /// Throws InputError (key `stages[i]…` / `motor_types[k]…`) for a bad motor type index or
  /// motor count, a thrust table with < 2 points, not starting at 0, not strictly increasing
  /// or with negative thrust, Isp ≤ 0, CTHRT ≤ 0, CTHR < 0 or negative propellant.
  explicit Propulsion(const Vehicle& v);
  /// The same model rebuilt in place for `v` (SixDof::assign): every stage's tables keep their
  /// storage, so a vehicle with the same stages and table lengths allocates nothing (the
  /// listing's thrust_angles_swapped copies each Stage). Throws as the constructor.
  void assign(const Vehicle& v);

  std::size_t stage_count() const noexcept { return stages_.size(); }

  /// Thrust and flow of stage i (see "One-sided evaluation"). Throws std::out_of_range.
  StageState stage_at(std::size_t i, double t_branch, double t) const;

  /// Propellant flow [kg/s] of every stage on the branch t_branch at t — exactly
  /// stage_at(i, t_branch, t).flow_kgps — into out[0 … stage_count()−1] in one pass.
  /// std::invalid_argument if `out` is shorter than stage_count(). No allocation.
  void flows(double t_branch, double t, std::span<double> out) const;

  /// Total thrust force and moment about cg_R (F_R position of the cg [m]) in F_B.
  /// flow_per_stage: empty, or ≥ stage_count() entries that receive each stage's flow
  /// [kg/s] (std::invalid_argument if too short). No allocation.
  void evaluate(double t_branch, double t, const Eigen::Vector3d& cg_R, ThrustOutput& out,
                std::span<double> flow_per_stage) const;

  /// Each stage's table reading on the branch t_branch at t into readings[0 … stage_count()−1],
  /// and its flow — exactly flows() — into flow_per_stage. std::invalid_argument if either is
  /// shorter than stage_count(). No allocation.
  void read(double t_branch, double t, std::span<StageReading> readings, std::span<double> flow_per_stage) const;

  /// evaluate() from the readings read() gave at the same (t_branch, t): the same thrust force,
  /// moment and plume factors bit for bit, without searching the tables again.
  /// std::invalid_argument if `readings` is shorter than stage_count(). No allocation.
  void evaluate(std::span<const StageReading> readings, const Eigen::Vector3d& cg_R, ThrustOutput& out) const;

  /// Every ignition, burnout, exhaustion and table breakpoint t_ig + CTHRT·τ_k of the
  /// non-failed stages, sorted; times closer than 1e-12·max(1, |t|) are merged (the first kept).
  std::vector<double> discontinuity_times() const;
  /// The same into `out` (its storage reused).
  void discontinuity_times(std::vector<double>& out) const;

  /// +inf for a failed stage (it never ignites).
  double ignition_time(std::size_t i) const;
  /// t_ig + CTHRT·τ_last; +inf for a failed stage.
  double burnout_time(std::size_t i) const;
  /// Time at which the propellant runs out before burnout; +inf if it never does.
  double exhaustion_time(std::size_t i) const;
  /// The listing's FSMOT for every stage's mass sums at a block pass at t (listing switch
  /// multi_motor_simplifications; docs/legacy.md §5): (1 + NMOT/2)/NMOT (integer division) for a
  /// stage burning at t (304's inclusive test); a stage not burning gets the value left by the
  /// last burning stage before it in stage order at t, else by the highest-numbered stage that
  /// burned most recently before t, else (nothing burned yet) the last stage's (loop 500).
  /// A function of t alone: it cannot see when the previous block pass was, and differs from
  /// the listing when a stage ignites or burns out between two block passes (the legacy loop
  /// carries the value instead: listing_fsmot_pass).
  void listing_fsmot(double t, std::span<double> out) const noexcept;
  /// The listing's FSMOT for every stage at one block pass at TIME t (loop 308), starting from
  /// `carry`, the value the previous block pass left (FSMOT is a static of MAIN; NaN: none yet,
  /// the last stage's of loop 500): a stage burning at t (304, both ends inclusive) sets it,
  /// every stage is summed with the value current at its turn. Returns the value this pass
  /// leaves for the next.
  double listing_fsmot_pass(double t, double carry, std::span<double> out) const noexcept;

  /// Any stage burning at t (t_ig ≤ t < t_bo).
  bool burning(double t) const noexcept;

  /// Impulse the stage's motors deliver over the burn, n·CTHR·CTHRT·∫T_table dτ [N·s]; 0 if failed.
  double total_impulse(std::size_t i) const;
  /// Propellant the stage's motors consume over the burn, n·min(m_loaded, ∫T_table dτ/(Isp g0))
  /// [kg]; 0 if failed.
  double propellant_consumed(std::size_t i) const;
  /// Loaded propellant of the stage (all motors) [kg].
  double loaded_propellant(std::size_t i) const;
  /// Closed-form propellant left in stage i at time t [kg] (the integral of the flow);
  /// continuous in t, so no branch argument.
  double propellant_remaining(std::size_t i, double t) const;

  /// Geometry of stage i's motors.
  const StageLayout& layout(std::size_t i) const;

  /// Human-readable mismatch warnings (loaded propellant vs ∫T_table dτ/(Isp g0) > 1 %).
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }

 private:
  struct StageData {
    StageLayout layout;
    std::vector<double> tau;         ///< table times τ_k [s]
    std::vector<double> thrust;      ///< T_table(τ_k) [N]
    std::size_t full_points = 0;     ///< the motor type's table length (tau is shorter after an early-burnout cut)
    std::vector<double> slope;       ///< segment slopes [N/s], size n−1
    std::vector<double> cum;         ///< ∫_0^τ_k T_table dτ [N·s]
    double n_motors = 1.0;
    double cthr = 1.0, cthrt = 1.0, isp_g0 = 1.0;
    double flow_den = 1.0;           ///< isp_g0·cthrt, the flow's divisor (2.5,4), formed once
    double m_loaded = 0.0;           ///< per motor [kg]
    double t_ig = 0.0, t_bo = 0.0, t_ex = 0.0;
    double plume_drag = 1.0, plume_normal = 1.0, plume_cp = 1.0;
    bool failed = false;
    bool offset_roll = true;         ///< (A2,9a) roll moment of the thrust point's arm
    bool intpl = false;              ///< listing switch intpl_bracket_tolerance
    bool burnout_inclusive = false;  ///< listing switch burnout_inclusive
  };
  const StageData& at(std::size_t i) const;
  /// Table thrust of stage s on the branch t_branch, evaluated at t; false if not burning.
  static bool table_thrust(const StageData& s, double t_branch, double t, double& T_table,
                           bool& flowing) noexcept;
  /// Stage i's burning motors at table thrust T_table added to out (force, moment about cg_R,
  /// thrust, plume factors of the latest ignition so far, tracked in latest_ignition).
  void add_stage(std::size_t i, double T_table, const Eigen::Vector3d& cg_R, ThrustOutput& out,
                 double& latest_ignition) const noexcept;

  std::vector<StageData> stages_;
  std::vector<std::string> warnings_;
};

}  // namespace balsim
