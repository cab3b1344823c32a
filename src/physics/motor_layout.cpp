// balsim — stage → motors expansion (A1.2 item 58) and the Appendix 2 thrust direction.
// See include/balsim/physics/motor_layout.hpp for the model, frames and units.
#include "balsim/physics/motor_layout.hpp"

#include <cmath>
#include <string>

#include "balsim/error.hpp"

namespace balsim {

Eigen::Vector3d to_cartesian_R(const Cylindrical& c) noexcept {
  // Listing, statements after label 500: Y = R·COS(P), Z = R·SIN(P).
  return {c.x_m, c.r_m * std::cos(c.phi_rad), c.r_m * std::sin(c.phi_rad)};
}

Eigen::Vector3d thrust_direction_B(double phi, double theta, double delta) noexcept {
  const double cp = std::cos(phi), sp = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cd = std::cos(delta), sd = std::sin(delta);
  // (A2,4a–c) divided by T_i: L_BTH (A2,1) applied to T^TH = (−T, 0, 0) (A2,2).
  return {cd * ct,                         //
          -(cd * st * sp + sd * cp),       //
          -(cd * st * cp - sd * sp)};
}

namespace {

/// Rotation by π about the F_R x-axis: (x, y, z) → (x, −y, −z), i.e. φ → φ + π.
Eigen::Vector3d mirror_R(const Eigen::Vector3d& p) { return {p.x(), -p.y(), -p.z()}; }

/// The same rotation applied to F_B components: also (x, y, z) → (x, −y, −z), because
/// L_RB = diag(−1, 1, −1) commutes with diag(1, −1, −1). Equals thrust_direction_B(φ + π, θ, δ).
Eigen::Vector3d mirror_B(const Eigen::Vector3d& e) { return {e.x(), -e.y(), -e.z()}; }

[[noreturn]] void bad_motor_count(const Stage& stage, const std::string& key) {
  throw InputError(key + ".motor_count", "must be 1, 2 or 3 (A1.2 item 56), got " + std::to_string(stage.motor_count));
}

StageLayout expand_checked(const Stage& stage);

}  // namespace

StageLayout expand_stage(const Stage& stage, std::string_view key) {
  if (stage.motor_count < 1 || stage.motor_count > 3) bad_motor_count(stage, std::string(key));
  return expand_checked(stage);
}

StageLayout expand_stage(const Stage& stage, std::size_t index) {
  if (stage.motor_count < 1 || stage.motor_count > 3) bad_motor_count(stage, indexed_key("stages", index));
  return expand_checked(stage);
}

namespace {

StageLayout expand_checked(const Stage& stage) {
  StageLayout out;
  out.count = static_cast<std::size_t>(stage.motor_count);

  MotorGeometry& key_motor = out.motors[0];
  key_motor.thrust_point_R = to_cartesian_R(stage.thrust_point);
  key_motor.case_cg_R = to_cartesian_R(stage.case_cg);
  key_motor.propellant_cg_R = to_cartesian_R(stage.propellant_cg);
  // Appendix 2: φ_TH is the thrust point's angular cylindrical coordinate (PTHR).
  key_motor.direction_B = thrust_direction_B(stage.thrust_point.phi_rad,
                                             stage.thrust_theta_rad, stage.thrust_delta_rad);
  key_motor.nozzle_torque_m = stage.nozzle_torque_m;

  if (out.count >= 2) {  // mirrored about the F_R x-axis (item 58)
    MotorGeometry& m = out.motors[1];
    m.thrust_point_R = mirror_R(key_motor.thrust_point_R);
    m.case_cg_R = mirror_R(key_motor.case_cg_R);
    m.propellant_cg_R = mirror_R(key_motor.propellant_cg_R);
    m.direction_B = mirror_B(key_motor.direction_B);
    m.nozzle_torque_m = stage.nozzle_torque_m;
  }
  if (out.count == 3) {  // on the axis, thrust along the axis (item 58)
    MotorGeometry& m = out.motors[2];
    m.thrust_point_R = {stage.thrust_point.x_m, 0.0, 0.0};
    m.case_cg_R = {stage.case_cg.x_m, 0.0, 0.0};
    m.propellant_cg_R = {stage.propellant_cg.x_m, 0.0, 0.0};
    m.direction_B = Eigen::Vector3d::UnitX();  // thrust_direction_B(0, 0, 0)
    m.nozzle_torque_m = stage.nozzle_torque_m;
  }
  return out;
}

}  // namespace

}  // namespace balsim
