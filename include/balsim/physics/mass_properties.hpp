// balsim — vehicle mass, centre of mass and inertia tensor with exact time derivatives.
//
// Model: DRES SM 1081 §2.5, (2.5,1)–(2.5,7), inertia convention (2.2,18a). Components:
//   * the empty airframe: a mass at its cg with its own principal inertias Ixx, Iyy, Izz
//     about that cg in F_B axes (A1.2 items 34–40);
//   * the payload: a point mass (items 41–44);
//   * every motor case: a point mass at the case cg of that motor (items 46, 63–65);
//   * every motor's propellant: a point mass FIXED at the propellant cg of that motor
//     (items 47, 66); only its mass changes (§2.5: "(x_PR, y_PR, z_PR) are not time variable").
//   Motors come from expand_stage() (A1.2 item 58); a stage's propellant is split equally
//   between its motors. Failed stages keep their cases and (unburnt) propellant.
//
// Equations, in F_B coordinates relative to the F_R origin, p_B = L_RB p_R = (−x_R, y_R, −z_R):
//   m  = Σ m_k                                                   (2.5,1)
//   S  = Σ m_k p_k,   c = S/m,   cg_R = L_RB c                     (2.5,3)
//   J  = Σ I_own + Σ m_k (|p_k|² 1 − p_k p_kᵀ)                       (about the F_R origin)
//   I  = J − m (|c|² 1 − c cᵀ) = J − (|S|² 1 − S Sᵀ)/m               (2.5,2a–f), parallel axis
// so I_xx = Σ m (y² + z²) …, and the off-diagonal entries are −I_xy with I_xy = Σ m x y
// (about the cg, F_B coordinates): the (2.2,18a) matrix. With the propellant masses
// P_i(t) (ṁ_prop,i = −flow_i, flow ≥ 0) the exact derivatives of the same formulas are
//   ṁ  = −Σ flow_i                                                  (2.5,5)
//   Ṡ  = −Σ flow_i s_i,   ċ = (Ṡ − ṁ c)/m                             (2.5,7)
//   J̇  = −Σ flow_i j_i
//   İ  = J̇ − [2 (S·Ṡ) 1 − Ṡ Sᵀ − S Ṡᵀ]/m + ṁ (|S|² 1 − S Sᵀ)/m²       (2.5,6), all 9 entries
// where s_i = (1/n_i) Σ_motors p and j_i = (1/n_i) Σ_motors (|p|² 1 − p pᵀ) are per kg of
// stage-i propellant (precomputed). This is (2.5,5)–(2.5,7) generalised to the full tensor.
//
// Differences from the listing (statements 300–331): it keeps products of inertia and
// lateral cg terms only for 1-motor stages (the mirrored pair of a 2- or 3-motor stage does
// cancel I_xy, I_xz and the lateral cg, but NOT the y-z product: the pair's entry
// I_B(y,z) = −Σ m y_B z_B = +Σ m y_R z_R = 2 m r² sin φ cos φ; balsim keeps it), and the
// printed d/dt lines need the readings of
// legacy-loop.md §3. Note also that (2.5,2e) as printed has the sign of I_xz wrong if Δx, Δz
// are read as F_R coordinates; the listing (XIXZ = +W x z) and balsim agree with (2.2,18a).
//
// Coast configurations: with no stage flowing, the result depends on the propellant masses
// alone; for the ones a flight holds between its burns — every stage full, then each ignition
// group in turn empty (the exhaustion event sets the propellant to exactly 0) — the
// constructor computes it once with the same code, and evaluate() returns that copy when the
// masses are equal (==) to one of them: bit for bit what the sums would give.
//
// Units: kg, kg/s, m, m/s, kg·m², kg·m²/s. evaluate() allocates nothing; the model is immutable.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/no_init.hpp"

namespace balsim {

struct MassProperties {
  MassProperties() = default;
  /// Eigen members uninitialised (no_init.hpp)
  explicit MassProperties(NoInit) : cg_R(), cg_dot_R(), inertia_B(), inertia_dot_B() {}
  double mass_kg = 0.0;
  double mass_dot_kgps = 0.0;                          ///< ≤ 0 while burning
  Eigen::Vector3d cg_R = Eigen::Vector3d::Zero();      ///< centre of mass in F_R [m]
  Eigen::Vector3d cg_dot_R = Eigen::Vector3d::Zero();  ///< its rate in F_R [m/s]
  Eigen::Matrix3d inertia_B = Eigen::Matrix3d::Zero();      ///< about the cg, F_B, (2.2,18a)
  Eigen::Matrix3d inertia_dot_B = Eigen::Matrix3d::Zero();  ///< exact d/dt of inertia_B
};

class MassModel {
 public:
  /// Throws InputError for a bad motor type index / motor count or negative masses.
  explicit MassModel(const Vehicle& v);
  /// The same model rebuilt in place for `v` (SixDof::assign): every table keeps its storage,
  /// so a vehicle with no more stages than the one before allocates nothing. Throws as the
  /// constructor.
  void assign(const Vehicle& v);

  std::size_t stage_count() const noexcept { return stages_.size(); }

  /// Propellant loaded in each stage (all its motors) [kg] — the initial state.
  const std::vector<double>& loaded_propellant_kg() const noexcept { return loaded_; }

  /// Mass properties for the given propellant masses per stage [kg] and consumption rates
  /// per stage [kg/s] (≥ 0 while burning; d(propellant)/dt = −flow). Both spans must have
  /// stage_count() entries (std::invalid_argument otherwise). Throws OutOfModelRange (a std::domain_error) if
  /// the total mass is not positive. No allocation.
  /// `fsmot_per_stage` (listing switch multi_motor_simplifications, Propulsion::listing_fsmot):
  /// each stage's propellant is summed as the listing sums it with that FSMOT; empty: exact.
  void evaluate(std::span<const double> propellant_per_stage_kg,
                std::span<const double> flow_per_stage_kgps, MassProperties& out,
                std::span<const double> fsmot_per_stage = {}) const;

  /// Relative axisymmetry defect at the given propellant masses: the largest of
  /// |I_xy|, |I_xz|, |I_yz| and |I_yy − I_zz| divided by max(I_yy, I_zz), and the lateral cg
  /// offset |(y_cg, z_cg)| divided by the transverse radius of gyration √(max(I_yy, I_zz)/m).
  /// 0 for a body that satisfies (2.5,8)–(2.5,9) with the cg on the x-axis.
  double asymmetry(std::span<const double> propellant_per_stage_kg) const;

  /// asymmetry() ≤ rel_tol at full propellant and at the end state (every non-failed stage
  /// empty; failed stages never burn and stay full). For validating Formulation::Axisymmetric
  /// / Nonrolling, whose equations assume (2.5,8)–(2.5,9).
  bool is_axisymmetric(double rel_tol) const;

  /// The largest asymmetry() along the flight's staging sequence: full, then after each group
  /// of stages with the same ignition time has burnt out (in ignition order), i.e. the coast
  /// phases between stages. ≥ the two states is_axisymmetric() checks. Stages burning
  /// simultaneously with different flows are not examined in between.
  double max_staging_asymmetry() const;

 private:
  struct StageMass {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();  ///< Σ p / n per kg of stage propellant [m]
    Eigen::Matrix3d j = Eigen::Matrix3d::Zero();  ///< Σ (|p|²1 − ppᵀ) / n per kg [m²]
    /// The listing's per-kg tensor jA + FSMOT·jB (key motor p: jA = diag(0, x², x²) with the
    /// products of j for NMOT = 1, none otherwise; jB = diag(y² + z², z², y²)).
    Eigen::Matrix3d jA = Eigen::Matrix3d::Zero(), jB = Eigen::Matrix3d::Zero();
    /// The listing's first-moment rate per kg/s (SWDX, SWDY, SWDZ): (x, y, z) of the key motor
    /// with y, z × FSMOT — for a pair too, whose exact Σ ṁ y, Σ ṁ z vanish.
    Eigen::Vector3d sA = Eigen::Vector3d::Zero(), sB = Eigen::Vector3d::Zero();
  };
  double fixed_mass_ = 0.0;
  Eigen::Vector3d fixed_S_ = Eigen::Vector3d::Zero();  ///< Σ m p of the fixed masses [kg·m]
  Eigen::Matrix3d fixed_J_ = Eigen::Matrix3d::Zero();  ///< fixed masses about the origin [kg·m²]
  /// The sums of evaluate() for the given masses and flows (no coast lookup).
  /// `fsmot_per_stage` as in evaluate() (empty: the exact sums).
  void compute(std::span<const double> propellant_per_stage_kg, std::span<const double> flow_per_stage_kgps,
               bool flowing, MassProperties& out, std::span<const double> fsmot_per_stage = {}) const;
  /// The propellant masses of the staging sequence (max_staging_asymmetry()): full, then after
  /// each ignition group (in ignition order; failed stages stay full).
  /// Returns the number of configurations; configuration k is seq[k·n … k·n + n−1] (n stages).
  /// `order`: work space. Both keep their storage (no allocation when they are large enough).
  std::size_t staging_sequence(std::vector<double>& seq, std::vector<std::size_t>& order) const;

  /// fixed_J_ as the listing sums it (multi_motor_simplifications): no products from the cases
  /// of a stage with NMOT ≠ 1 (statement 519 skipped).
  Eigen::Matrix3d fixed_J_listing_ = Eigen::Matrix3d::Zero();
  std::vector<StageMass> stages_;
  std::vector<double> loaded_;
  std::vector<double> ignition_;  ///< per stage; +inf if failed
  /// Coast configurations (header): coast_prop_[k·n … k·n + n−1] the propellant per stage of
  /// configuration k, coast_[k] its mass properties without flow; the last one first in the lookup.
  std::vector<double> coast_prop_;
  std::vector<MassProperties> coast_;
  /// assign()'s work space (the staging sequence, its order, zero flows), kept for the next one.
  std::vector<double> work_prop_, work_flow_;
  std::vector<std::size_t> work_order_;
};

}  // namespace balsim
