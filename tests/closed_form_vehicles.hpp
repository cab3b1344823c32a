// Vehicles for closed-form tests: built in code so that every number is visible.
#pragma once

#include <numbers>

#include "balsim/model/vehicle.hpp"

namespace balsim::testing {

inline constexpr double kPi = std::numbers::pi;

/// A body with no aerodynamic coefficients (so no aerodynamic force or moment whatever
/// the air does), constant gravity g0, no motor firing before `t_stop` unless `thrust_N` > 0.
inline Vehicle inert_body(double mass_kg = 10.0) {
  Vehicle v;
  v.name = "inert";
  v.sim.t_stop_s = 1000.0;
  v.sim.sample_dt_s = 0.5;
  v.gravity.model = GravityModel::Constant;
  v.gravity.g0_mps2 = 9.80665;
  v.aero.ref_diameter_m = 0.1;
  v.aero.ref_area_m2 = kPi * 0.05 * 0.05;
  v.aero.mach = {0.0, 5.0};
  v.aero.cd = {0.0, 0.0};
  v.aero.cn_alpha = {0.0, 0.0};
  v.aero.xcp_m = {0.5, 0.5};
  v.airframe.mass_kg = mass_kg;
  v.airframe.cg = {0.5, 0.0, 0.0};
  v.airframe.ixx_kgm2 = 0.05;
  v.airframe.iyy_kgm2 = 1.0;
  v.airframe.izz_kgm2 = 1.0;
  // One motor type and one stage that is marked failed: the body carries its case but never thrusts.
  MotorType m;
  m.name = "dummy";
  m.case_mass_kg = 1e-3;
  m.propellant_mass_kg = 1e-3;
  m.isp_s = 200.0;
  m.thrust.x = {0.0, 1.0};
  m.thrust.y = {200.0 * 9.80665 * 1e-3, 200.0 * 9.80665 * 1e-3};  // impulse/(Isp g0) = loaded
  v.motor_types.push_back(m);
  Stage s;
  s.name = "none";
  s.motor_type = 0;
  s.failed = true;
  s.thrust_point = {1.0, 0.0, 0.0};
  s.case_cg = {0.5, 0.0, 0.0};
  s.propellant_cg = {0.5, 0.0, 0.0};
  v.stages.push_back(s);
  return v;
}

/// One on-axis motor with constant thrust T for t_b seconds, propellant exactly T t_b/(Isp g0).
inline void add_constant_motor(Vehicle& v, double thrust_N, double burn_s, double isp_s, double t_ig = 0.0) {
  MotorType m;
  m.name = "const";
  m.case_mass_kg = 1.0;
  m.isp_s = isp_s;
  m.propellant_mass_kg = thrust_N * burn_s / (isp_s * kIspG0);
  m.thrust.x = {0.0, burn_s};
  m.thrust.y = {thrust_N, thrust_N};
  v.motor_types.push_back(m);
  Stage s;
  s.name = "main";
  s.motor_type = static_cast<int>(v.motor_types.size()) - 1;
  s.ignition_time_s = t_ig;
  s.thrust_point = {1.0, 0.0, 0.0};
  s.case_cg = {0.5, 0.0, 0.0};
  s.propellant_cg = {0.5, 0.0, 0.0};
  v.stages.push_back(s);
}

}  // namespace balsim::testing
