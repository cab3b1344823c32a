// balsim — expansion of a Stage into its individual rocket motors (geometry only).
//
// Model: DRES SM 1081, Appendix 1 A1.2 items 55–67 and Appendix 2.
//   * A stage has 1–3 motors of one type (item 56). Motor 1 (the "key" motor) sits at the
//     input coordinates (items 58–66). With motor_count ≥ 2, motor 2 is the key motor
//     mirrored about the F_R x-axis (a rotation by π about x: φ → φ + π for the thrust point,
//     the case cg and the propellant cg; same θ_TH and δ_TH). With motor_count = 3, motor 3
//     is ON the axis (r = 0) at the key motor's x coordinates with its thrust along the
//     axis (φ = θ = δ = 0) (item 58).
//   * Thrust direction (A2,1) applied to (A2,2), normalised by T (A2,4):
//       e_B = ( cosδ cosθ,
//              −(cosδ sinθ sinφ + sinδ cosφ),
//              −(cosδ sinθ cosφ − sinδ sinφ) )
//     with φ = φ_TH = the thrust point's cylindrical angle (Appendix 2 requires this),
//     θ = θ_TH = DTHR (Stage::thrust_theta_rad), δ = δ_TH = ATHR (Stage::thrust_delta_rad),
//     the one-to-one correspondence (PTHR, DTHR, ATHR) ↔ (φ, θ, δ) printed in Appendix 2.
//     NOTE: the listing (statements after label 500) uses DTHR where Appendix 2 has δ and
//     ATHR where it has θ (CFY = −cos D sin A sin P − sin D cos P); balsim follows the
//     printed Appendix 2 correspondence.
//   * Nozzle roll torque (A2,3),(A2,5): M_nz,B = nozzle_torque_m · T · e_B, i.e. about the
//     motor's own thrust axis; every motor of the stage carries the stage's TORQL.
//
// Frames: F_R (x rearward from the nose datum, cylindrical y = r cos φ, z = r sin φ);
// F_B components of vectors: v_B = L_RB v_R with L_RB = diag(−1, 1, −1).
// Units: metres, radians; directions are unit vectors (dimensionless).
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/frames.hpp"  // R_to_B

namespace balsim {

/// F_R Cartesian coordinates of a cylindrical position: (x, r cos φ, r sin φ) [m].
Eigen::Vector3d to_cartesian_R(const Cylindrical& c) noexcept;

/// Unit thrust direction in F_B from the Appendix 2 Euler angles (A2,1),(A2,4):
/// phi = φ_TH, theta = θ_TH (DTHR), delta = δ_TH (ATHR) [rad].
Eigen::Vector3d thrust_direction_B(double phi, double theta, double delta) noexcept;

/// One motor's geometry.
struct MotorGeometry {
  Eigen::Vector3d thrust_point_R = Eigen::Vector3d::Zero();   ///< point of action, F_R [m]
  Eigen::Vector3d case_cg_R = Eigen::Vector3d::Zero();        ///< empty-case cg, F_R [m]
  Eigen::Vector3d propellant_cg_R = Eigen::Vector3d::Zero();  ///< propellant cg, F_R [m]
  Eigen::Vector3d direction_B = Eigen::Vector3d::UnitX();     ///< unit thrust direction, F_B
  double nozzle_torque_m = 0.0;  ///< TORQL: roll torque about direction_B per unit thrust [m]
};

/// The motors of one stage (fixed capacity 3, A1.2 item 56).
struct StageLayout {
  std::array<MotorGeometry, 3> motors{};
  std::size_t count = 0;
  std::span<const MotorGeometry> active() const noexcept { return {motors.data(), count}; }
};

/// Expands a stage per A1.2 item 58 (see the header comment). Throws InputError (key
/// `<key>.motor_count`) unless 1 ≤ motor_count ≤ 3. A failed stage is expanded like any
/// other (its cases and propellant still have mass); Propulsion never lets it thrust.
/// The mirrored motor is built by negating y and z exactly (≡ φ + π, without the rounding
/// of cos(φ + π)), so mirrored contributions cancel to the last bit.
StageLayout expand_stage(const Stage& stage, std::string_view key = "stage");
/// The same with the key `stages[index]`, built only when it throws (no allocation otherwise).
StageLayout expand_stage(const Stage& stage, std::size_t index);

}  // namespace balsim
