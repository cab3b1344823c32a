// Shared helpers for the vehicle-file tests: a minimal valid file, text edits that keep
// track of line numbers, an error-message checker and a field-by-field Vehicle comparison.
#pragma once

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"

namespace fixture {

inline const std::string kMinimal = R"(name: minimal
launch:
  elevation_deg: 45
  p_dps: 360
aerodynamics:
  reference_diameter_m: 0.1
  mach_table:
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:
      - [0.0, 0.5, 10.0, 1.5]
      - [2.0, 0.6, 9.0, 1.6]
  clp: -10
  cmq: -500
airframe:
  mass_kg: 10
  cg: {x_m: 0.8}
  ixx_kgm2: 0.02
  iyy_kgm2: 2.0
motors:
  m1:
    case_mass_kg: 2.0
    propellant_mass_kg: 3.0
    isp_s: 220
    thrust:
      - [0, 0]
      - [0.1, 5000]
      - [1.0, 5000]
      - [1.1, 0]
stages:
  - motor: m1
    ignition_time_s: 0
    thrust_point: {x_m: 2.0}
    case_cg: {x_m: 1.6, r_m: 0.01, phi_deg: 90}
    propellant_cg: {x_m: 1.5}
)";

/// `text` with the first occurrence of `from` replaced by `to` (which must exist).
inline std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "fixture text lacks '" << from << "'");
  return text.substr(0, at) + to + text.substr(at + from.size());
}

/// 1-based line of the first occurrence of `needle`.
inline int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "text lacks '" << needle << "'");
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

/// A scratch directory (outside the repository) for thrust files written by tests.
inline std::string scratch_dir() {
  const auto d = std::filesystem::temp_directory_path() / "balsim_test_vehicle_yaml";
  std::filesystem::create_directories(d);
  return d.string();
}
inline std::string write_file(const std::string& name, const std::string& content) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path) << content;
  return path;
}

/// Parses `text` as "bad.yaml" and checks the InputError: file, the 1-based line `line`,
/// and that the message contains every one of `parts` (key path, expectation, ...).
inline void expect_error(const std::string& text, int line, std::initializer_list<std::string> parts,
                         const std::string& file = "bad.yaml") {
  try {
    balsim::parse_vehicle_yaml(text, "bad.yaml", scratch_dir());
    BOOST_ERROR("no InputError thrown; expected one at line " << line);
  } catch (const balsim::InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_MESSAGE("message: " << msg);
    BOOST_TEST(e.file() == file);
    BOOST_TEST(e.line() == line, "line " << e.line() << " != " << line << " in: " << msg);
    BOOST_TEST(e.column() >= 1);
    BOOST_TEST(msg.find(file + ":" + std::to_string(line) + ":") == 0, "location prefix: " << msg);
    for (const auto& p : parts)
      BOOST_TEST(msg.find(p) != std::string::npos, "'" << msg << "' lacks '" << p << "'");
  }
}

inline void same_cyl(const balsim::Cylindrical& a, const balsim::Cylindrical& b) {
  BOOST_TEST(a.x_m == b.x_m);
  BOOST_TEST(a.r_m == b.r_m);
  BOOST_TEST(a.phi_rad == b.phi_rad);
}

/// Exact, field-by-field equality (Vehicle::source excepted: it names the file).
inline void same_vehicle(const balsim::Vehicle& a, const balsim::Vehicle& b) {
  BOOST_TEST(a.name == b.name);
  BOOST_TEST((a.sim.formulation == b.sim.formulation));
  BOOST_TEST((a.sim.attitude == b.sim.attitude));
  BOOST_TEST(a.sim.t_stop_s == b.sim.t_stop_s);
  BOOST_TEST(a.sim.alt_stop_m == b.sim.alt_stop_m);
  BOOST_TEST(a.sim.sample_dt_s == b.sim.sample_dt_s);
  BOOST_TEST(a.sim.dt_coast_s == b.sim.dt_coast_s);
  BOOST_TEST(a.sim.dt_burn_s == b.sim.dt_burn_s);
  const auto &la = a.launch, &lb = b.launch;
  BOOST_TEST(la.rail_length_m == lb.rail_length_m);
  BOOST_TEST(la.x0_m == lb.x0_m);
  BOOST_TEST(la.y0_m == lb.y0_m);
  BOOST_TEST(la.altitude_m == lb.altitude_m);
  BOOST_TEST(la.u0_mps == lb.u0_mps);
  BOOST_TEST(la.v0_mps == lb.v0_mps);
  BOOST_TEST(la.w0_mps == lb.w0_mps);
  BOOST_TEST(la.theta0_rad == lb.theta0_rad);
  BOOST_TEST(la.psi0_rad == lb.psi0_rad);
  BOOST_TEST(la.phi0_rad == lb.phi0_rad);
  BOOST_TEST(la.p0_radps == lb.p0_radps);
  BOOST_TEST(la.q0_radps == lb.q0_radps);
  BOOST_TEST(la.r0_radps == lb.r0_radps);
  BOOST_TEST((a.atmosphere.model == b.atmosphere.model));
  BOOST_TEST(a.atmosphere.dev_alt_m == b.atmosphere.dev_alt_m);
  BOOST_TEST(a.atmosphere.dev_temperature_pct == b.atmosphere.dev_temperature_pct);
  BOOST_TEST(a.atmosphere.dev_pressure_pct == b.atmosphere.dev_pressure_pct);
  BOOST_TEST((a.gravity.model == b.gravity.model));
  BOOST_TEST(a.gravity.g0_mps2 == b.gravity.g0_mps2);
  BOOST_TEST(a.gravity.r_earth_m == b.gravity.r_earth_m);
  BOOST_TEST((a.earth.model == b.earth.model));
  BOOST_TEST((a.earth.gravity == b.earth.gravity));
  BOOST_TEST(a.earth.j2 == b.earth.j2);
  BOOST_TEST(a.earth.latitude_rad == b.earth.latitude_rad);
  BOOST_TEST(a.earth.longitude_rad == b.earth.longitude_rad);
  BOOST_TEST(a.wind.alt_m == b.wind.alt_m);
  BOOST_TEST(a.wind.w1_mps == b.wind.w1_mps);
  BOOST_TEST(a.wind.w2_mps == b.wind.w2_mps);
  BOOST_TEST(a.wind.w3_mps == b.wind.w3_mps);
  const auto &aa = a.aero, &ab = b.aero;
  BOOST_TEST(aa.ref_diameter_m == ab.ref_diameter_m);
  BOOST_TEST(aa.ref_area_m2 == ab.ref_area_m2);
  BOOST_TEST(aa.mach == ab.mach);
  BOOST_TEST(aa.cd == ab.cd);
  BOOST_TEST(aa.cn_alpha == ab.cn_alpha);
  BOOST_TEST(aa.cn_beta == ab.cn_beta);
  BOOST_TEST(aa.xcp_m == ab.xcp_m);
  BOOST_TEST((aa.drag_axis == ab.drag_axis));
  BOOST_TEST(aa.fxcd == ab.fxcd);
  BOOST_TEST(aa.fxcn == ab.fxcn);
  BOOST_TEST(aa.dxcp_m == ab.dxcp_m);
  BOOST_TEST(aa.clp == ab.clp);
  BOOST_TEST(aa.cmq == ab.cmq);
  BOOST_TEST(aa.cnr == ab.cnr);
  BOOST_TEST((aa.clp_length_m == ab.clp_length_m));
  BOOST_TEST((aa.cmq_length_m == ab.cmq_length_m));
  BOOST_TEST((aa.cnr_length_m == ab.cnr_length_m));
  BOOST_TEST(aa.clr == ab.clr);
  BOOST_TEST(aa.cnp == ab.cnp);
  BOOST_TEST(aa.cl_delta == ab.cl_delta);
  BOOST_TEST(aa.fin_cant_rad == ab.fin_cant_rad);
  BOOST_TEST(aa.pf_cl_alpha == ab.pf_cl_alpha);
  BOOST_TEST(aa.pf_cant_rad == ab.pf_cant_rad);
  BOOST_TEST(aa.pf_x_m == ab.pf_x_m);
  BOOST_TEST(aa.pf_phi_rad == ab.pf_phi_rad);
  BOOST_TEST(aa.pf_efficiency == ab.pf_efficiency);
  BOOST_TEST(a.airframe.mass_kg == b.airframe.mass_kg);
  same_cyl(a.airframe.cg, b.airframe.cg);
  BOOST_TEST(a.airframe.ixx_kgm2 == b.airframe.ixx_kgm2);
  BOOST_TEST(a.airframe.iyy_kgm2 == b.airframe.iyy_kgm2);
  BOOST_TEST(a.airframe.izz_kgm2 == b.airframe.izz_kgm2);
  BOOST_TEST(a.payload.mass_kg == b.payload.mass_kg);
  same_cyl(a.payload.cg, b.payload.cg);
  BOOST_REQUIRE_EQUAL(a.motor_types.size(), b.motor_types.size());
  for (std::size_t i = 0; i < a.motor_types.size(); ++i) {
    const auto &ma = a.motor_types[i], &mb = b.motor_types[i];
    BOOST_TEST(ma.name == mb.name);
    BOOST_TEST(ma.case_mass_kg == mb.case_mass_kg);
    BOOST_TEST(ma.propellant_mass_kg == mb.propellant_mass_kg);
    BOOST_TEST(ma.isp_s == mb.isp_s);
    BOOST_TEST(ma.thrust_factor == mb.thrust_factor);
    BOOST_TEST(ma.time_factor == mb.time_factor);
    BOOST_TEST(ma.thrust.x == mb.thrust.x);
    BOOST_TEST(ma.thrust.y == mb.thrust.y);
  }
  BOOST_REQUIRE_EQUAL(a.stages.size(), b.stages.size());
  for (std::size_t i = 0; i < a.stages.size(); ++i) {
    const auto &sa = a.stages[i], &sb = b.stages[i];
    BOOST_TEST(sa.name == sb.name);
    BOOST_TEST(sa.motor_type == sb.motor_type);
    BOOST_TEST(sa.motor_count == sb.motor_count);
    BOOST_TEST(sa.ignition_time_s == sb.ignition_time_s);
    same_cyl(sa.thrust_point, sb.thrust_point);
    BOOST_TEST(sa.thrust_theta_rad == sb.thrust_theta_rad);
    BOOST_TEST(sa.thrust_delta_rad == sb.thrust_delta_rad);
    same_cyl(sa.case_cg, sb.case_cg);
    same_cyl(sa.propellant_cg, sb.propellant_cg);
    BOOST_TEST(sa.nozzle_torque_m == sb.nozzle_torque_m);
    BOOST_TEST(sa.plume_drag == sb.plume_drag);
    BOOST_TEST(sa.plume_normal == sb.plume_normal);
    BOOST_TEST(sa.plume_cp == sb.plume_cp);
    BOOST_TEST(sa.failed == sb.failed);
    BOOST_TEST(sa.burn_fraction == sb.burn_fraction);
  }
  BOOST_TEST(a.observer.x_m == b.observer.x_m);
  BOOST_TEST(a.observer.y_m == b.observer.y_m);
  BOOST_TEST(a.observer.z_m == b.observer.z_m);
  BOOST_TEST(a.observer.psi_rad == b.observer.psi_rad);
}

}  // namespace fixture
