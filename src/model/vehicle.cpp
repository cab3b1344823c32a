// balsim — validate(const Vehicle&): the invariants the physics relies on, independent of
// the file format. Key paths are the YAML vehicle format's names (docs/vehicle-format.md),
// with motor types and stages addressed by index: "motors[0].isp_s", "stages[1].motor",
// "aerodynamics.mach_table.rows[3]", "motors[0].thrust[2]". The YAML loader maps these
// paths back to a line and column; for a Vehicle built in code they are the whole message.
#include <array>
#include <cmath>
#include <initializer_list>
#include <span>
#include <numbers>
#include <string>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/model/vehicle.hpp"

namespace balsim {
namespace {

double deg(double rad) { return rad * (180.0 / std::numbers::pi); }

// Key paths are built only when a check fails (key_string, balsim/error.hpp).
/// key + suffix, built on demand.
template <class K>
auto sub(const K& key, const char* suffix) {
  return [&key, suffix] { return key_string(key) + suffix; };
}
/// key[i], built on demand.
template <class K>
auto key_at(const K& key, std::size_t i) {
  return [&key, i] { return indexed_key(key_string(key), i); };
}

template <class K>
[[noreturn]] void fail(const K& key, const std::string& problem) {
  throw InputError(key_string(key), problem);
}
template <class K>
void finite(const K& key, double v) {
  if (!std::isfinite(v)) fail(key, "got " + message_number(v) + "; expected a finite number");
}
template <class K>
void positive(const K& key, double v, const char* what) {
  finite(key, v);
  if (!(v > 0)) fail(key, "got " + message_number(v) + "; expected " + what + " > 0");
}
template <class K>
void non_negative(const K& key, double v, const char* what) {
  finite(key, v);
  if (!(v >= 0)) fail(key, "got " + message_number(v) + "; expected " + what + " >= 0");
}
template <class K>
void cylindrical(const K& key, const Cylindrical& c) {
  finite(sub(key, ".x_m"), c.x_m);
  non_negative(sub(key, ".r_m"), c.r_m, "a radius");
  finite(sub(key, ".phi_deg"), c.phi_rad);
}

/// x strictly increasing, every y finite; `row` names row i.
template <class K>
void table_rows(const K& rows_key, const std::vector<double>& x,
                std::span<const std::vector<double>* const> ys, const char* xname) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto key = key_at(rows_key, i);
    finite(key, x[i]);
    for (const auto* y : ys) finite(key, (*y)[i]);
    if (i > 0 && !(x[i] > x[i - 1]))
      fail(key, std::string(xname) + " " + message_number(x[i]) + " does not exceed the previous row's " +
                    message_number(x[i - 1]) + "; expected strictly increasing " + xname + " values");
  }
}
template <class K>
void table_rows(const K& rows_key, const std::vector<double>& x,
                std::initializer_list<const std::vector<double>*> ys, const char* xname) {
  table_rows(rows_key, x, std::span<const std::vector<double>* const>(ys.begin(), ys.size()), xname);
}

void sizes_match(const char* key, std::size_t n, std::size_t m, const char* what) {
  if (n != m)
    fail(key, std::string(what) + " has " + std::to_string(m) + " values for " +
                  std::to_string(n) + " rows; expected one per row");
}

void check_aero(const AeroSpec& a) {
  positive("aerodynamics.reference_diameter_m", a.ref_diameter_m, "a diameter");
  positive("aerodynamics.reference_area_m2", a.ref_area_m2, "an area");
  const char* t = "aerodynamics.mach_table";
  const std::size_t n = a.mach.size();
  if (n < 2)
    fail(t, "has " + std::to_string(n) + " rows; expected at least 2 Mach numbers");
  sizes_match(t, n, a.cd.size(), "cd");
  sizes_match(t, n, a.cn_alpha.size(), "cn_alpha");
  sizes_match(t, n, a.xcp_m.size(), "xcp_m");
  if (!a.cn_beta.empty()) sizes_match(t, n, a.cn_beta.size(), "cn_beta");
  const std::array<const std::vector<double>*, 4> ys{&a.cd, &a.cn_alpha, &a.xcp_m, &a.cn_beta};
  const char* rows = "aerodynamics.mach_table.rows";
  table_rows(rows, a.mach, std::span(ys.data(), a.cn_beta.empty() ? 3 : 4), "mach");
  if (a.mach[0] < 0) fail("aerodynamics.mach_table.rows[0]", "mach " + message_number(a.mach[0]) + "; expected >= 0");
  for (std::size_t i = 0; i < n; ++i)
    if (a.cd[i] < 0)
      fail(key_at(rows, i), "cd " + message_number(a.cd[i]) + "; expected a drag coefficient >= 0");
  non_negative("aerodynamics.fxcd", a.fxcd, "a factor");
  non_negative("aerodynamics.fxcn", a.fxcn, "a factor");
  finite("aerodynamics.dxcp_m", a.dxcp_m);
  finite("aerodynamics.clp", a.clp);
  finite("aerodynamics.cmq", a.cmq);
  finite("aerodynamics.cnr", a.cnr);
  finite("aerodynamics.clr", a.clr);
  finite("aerodynamics.cnp", a.cnp);
  for (auto [key, len] : {std::pair{"aerodynamics.clp_length_m", &a.clp_length_m},
                          std::pair{"aerodynamics.cmq_length_m", &a.cmq_length_m},
                          std::pair{"aerodynamics.cnr_length_m", &a.cnr_length_m}})
    if (*len) positive(key, **len, "a length");
  finite("aerodynamics.cl_delta", a.cl_delta);
  finite("aerodynamics.fin_cant_deg", a.fin_cant_rad);
  finite("aerodynamics.pseudo_fin.cl_alpha", a.pf_cl_alpha);
  finite("aerodynamics.pseudo_fin.cant_deg", a.pf_cant_rad);
  finite("aerodynamics.pseudo_fin.x_m", a.pf_x_m);
  finite("aerodynamics.pseudo_fin.phi_deg", a.pf_phi_rad);
  finite("aerodynamics.pseudo_fin.efficiency", a.pf_efficiency);
}

void check_motor(const MotorType& m, std::size_t i, const std::vector<MotorType>& all) {
  const auto k = key_at("motors", i);
  if (m.name.empty()) fail(sub(k, ".name"), "is empty; expected a motor name");
  for (std::size_t j = 0; j < i; ++j)
    if (all[j].name == m.name)
      fail(sub(k, ".name"), "'" + m.name + "' is used twice; expected unique motor names");
  // 0 is a vehicle the listing flies: no motor case, or a coasting (or burnt-out) motor.
  non_negative(sub(k, ".case_mass_kg"), m.case_mass_kg, "a mass");
  non_negative(sub(k, ".propellant_mass_kg"), m.propellant_mass_kg, "a mass");
  positive(sub(k, ".isp_s"), m.isp_s, "a specific impulse");
  positive(sub(k, ".thrust_factor"), m.thrust_factor, "a factor");
  positive(sub(k, ".time_factor"), m.time_factor, "a factor");
  const auto& th = m.thrust;
  const auto thrust = sub(k, ".thrust");
  if (th.x.size() != th.y.size())
    fail(thrust, std::to_string(th.x.size()) + " times but " +
                            std::to_string(th.y.size()) + " thrusts; expected equal counts");
  if (th.x.size() < 2)
    fail(thrust, "has " + std::to_string(th.x.size()) +
                            " rows; expected at least 2 [t_s, thrust_N] rows");
  table_rows(thrust, th.x, {&th.y}, "time");
  if (th.x[0] != 0.0)
    fail(key_at(thrust, 0), "starts at t = " + message_number(th.x[0]) +
                               " s; expected a thrust table starting at t = 0 (ignition)");
  for (std::size_t j = 0; j < th.y.size(); ++j)
    if (th.y[j] < 0)
      fail(key_at(thrust, j), "thrust " + message_number(th.y[j]) + " N; expected thrust >= 0");
}

void check_stage(const Stage& s, std::size_t i, std::size_t n_motor_types) {
  const auto k = key_at("stages", i);
  if (n_motor_types == 0)
    fail(sub(k, ".motor"), "no motor types are defined; expected an entry of motors");
  if (s.motor_type < 0 || static_cast<std::size_t>(s.motor_type) >= n_motor_types)
    fail(sub(k, ".motor"), "motor type index " + std::to_string(s.motor_type) + "; expected 0.." +
                           std::to_string(n_motor_types - 1) + " (an entry of motors)");
  if (s.motor_count < 1 || s.motor_count > 3)
    fail(sub(k, ".count"), "got " + std::to_string(s.motor_count) +
                           "; expected 1, 2 or 3 motors per stage (A1.2 item 56)");
  non_negative(sub(k, ".ignition_time_s"), s.ignition_time_s, "an ignition time");
  cylindrical(sub(k, ".thrust_point"), s.thrust_point);
  finite(sub(k, ".theta_deg"), s.thrust_theta_rad);
  finite(sub(k, ".delta_deg"), s.thrust_delta_rad);
  cylindrical(sub(k, ".case_cg"), s.case_cg);
  cylindrical(sub(k, ".propellant_cg"), s.propellant_cg);
  finite(sub(k, ".nozzle_torque_m"), s.nozzle_torque_m);
  non_negative(sub(k, ".plume_drag"), s.plume_drag, "a factor");
  non_negative(sub(k, ".plume_normal"), s.plume_normal, "a factor");
  non_negative(sub(k, ".plume_cp"), s.plume_cp, "a factor");
  if (!(s.burn_fraction > 0.0 && s.burn_fraction <= 1.0))
    fail(sub(k, ".burn_fraction"), "got " + message_number(s.burn_fraction) +
                                       "; expected a fraction of the burn in (0, 1] (a burn of 0 is a failed stage)");
}

/// A1.4.4: NOROL = 0 and 1 need axisymmetric mass, inertia and aerodynamics; NOROL = 1
/// (non-rolling F_B') also axisymmetric thrust.
void check_symmetry(const Vehicle& v) {
  const Formulation f = v.sim.formulation;
  if (f == Formulation::General) return;
  const auto why = [f](const char* expected) {
    return std::string("simulation.formulation is ") + (f == Formulation::Axisymmetric ? "axisymmetric" : "nonrolling") +
           ", which needs an axisymmetric vehicle (SM 1081 A1.4.4); expected " + expected;
  };
  if (v.airframe.izz_kgm2 != v.airframe.iyy_kgm2)
    fail("airframe.izz_kgm2", why("izz_kgm2 == iyy_kgm2 (use formulation: general)"));
  if (v.airframe.cg.r_m != 0) fail("airframe.cg.r_m", why("r_m = 0"));
  if (v.payload.cg.r_m != 0) fail("payload.cg.r_m", why("r_m = 0"));
  if (v.aero.pf_cl_alpha != 0) fail("aerodynamics.pseudo_fin.cl_alpha", why("no pseudo fin"));
  if (!v.aero.cn_beta.empty() && v.aero.cn_beta != v.aero.cn_alpha)
    fail("aerodynamics.mach_table", why("cn_beta equal to cn_alpha"));
  if (v.aero.cnr != v.aero.cmq) fail("aerodynamics.cnr", why("cnr == cmq"));
  const double b = v.aero.ref_diameter_m;
  if (v.aero.cnr_length_m.value_or(b) != v.aero.cmq_length_m.value_or(b))
    fail("aerodynamics.cnr_length_m", why("cnr_length_m == cmq_length_m"));
  if (v.aero.clr != 0) fail("aerodynamics.clr", why("no cross term clr"));
  if (v.aero.cnp != 0) fail("aerodynamics.cnp", why("no cross term cnp"));
  if (f != Formulation::Nonrolling) return;
  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    const Stage& s = v.stages[i];
    const auto k = key_at("stages", i);
    if (s.thrust_theta_rad != 0) fail(sub(k, ".theta_deg"), why("theta_deg = 0"));
    if (s.motor_count == 1) {  // a single motor must sit on the axis
      if (s.thrust_point.r_m != 0) fail(sub(k, ".thrust_point.r_m"), why("r_m = 0"));
      if (s.case_cg.r_m != 0) fail(sub(k, ".case_cg.r_m"), why("r_m = 0"));
      if (s.propellant_cg.r_m != 0) fail(sub(k, ".propellant_cg.r_m"), why("r_m = 0"));
    }
  }
}

}  // namespace

void validate(const Vehicle& v) {
  const SimulationSpec& s = v.sim;
  positive("simulation.t_stop_s", s.t_stop_s, "a time");
  finite("simulation.alt_stop_m", s.alt_stop_m);
  positive("simulation.sample_dt_s", s.sample_dt_s, "an interval");
  positive("simulation.dt_burn_s", s.dt_burn_s, "a step");
  positive("simulation.dt_coast_s", s.dt_coast_s, "a step");

  const LaunchSpec& l = v.launch;
  // < 0: no launcher, even on the first pass of the legacy loop (the listing's SGUID < 0).
  finite("launch.rail_length_m", l.rail_length_m);
  finite("launch.x_m", l.x0_m);
  finite("launch.y_m", l.y0_m);
  finite("launch.altitude_m", l.altitude_m);
  finite("launch.u_mps", l.u0_mps);
  finite("launch.v_mps", l.v0_mps);
  finite("launch.w_mps", l.w0_mps);
  finite("launch.elevation_deg", l.theta0_rad);
  if (std::abs(l.theta0_rad) > std::numbers::pi / 2)
    fail("launch.elevation_deg",
         "got " + message_number(deg(l.theta0_rad)) + " deg; expected an elevation within [-90, 90] deg");
  finite("launch.azimuth_deg", l.psi0_rad);
  finite("launch.roll_deg", l.phi0_rad);
  finite("launch.p_dps", l.p0_radps);
  finite("launch.q_dps", l.q0_radps);
  finite("launch.r_dps", l.r0_radps);

  const AtmosphereSpec& at = v.atmosphere;
  sizes_match("environment.atmosphere_deviations", at.dev_alt_m.size(),
              at.dev_temperature_pct.size(), "dT_pct");
  sizes_match("environment.atmosphere_deviations", at.dev_alt_m.size(),
              at.dev_pressure_pct.size(), "dp_pct");
  table_rows("environment.atmosphere_deviations", at.dev_alt_m,
             {&at.dev_temperature_pct, &at.dev_pressure_pct}, "altitude");
  for (std::size_t i = 0; i < at.dev_alt_m.size(); ++i)
    if (at.dev_temperature_pct[i] <= -100 || at.dev_pressure_pct[i] <= -100)
      fail(key_at("environment.atmosphere_deviations", i),
           "a deviation of -100 % or less; expected dT_pct, dp_pct > -100 "
           "(positive absolute temperature and pressure)");
  positive("environment.g0_mps2", v.gravity.g0_mps2, "gravity");
  positive("environment.earth_radius_m", v.gravity.r_earth_m, "a radius");

  const WindSpec& w = v.wind;
  sizes_match("environment.wind", w.alt_m.size(), w.w1_mps.size(), "w1_mps");
  sizes_match("environment.wind", w.alt_m.size(), w.w2_mps.size(), "w2_mps");
  sizes_match("environment.wind", w.alt_m.size(), w.w3_mps.size(), "w3_mps");
  table_rows("environment.wind", w.alt_m, {&w.w1_mps, &w.w2_mps, &w.w3_mps}, "altitude");

  check_aero(v.aero);

  positive("airframe.mass_kg", v.airframe.mass_kg, "a mass");
  cylindrical("airframe.cg", v.airframe.cg);
  positive("airframe.ixx_kgm2", v.airframe.ixx_kgm2, "a moment of inertia");
  positive("airframe.iyy_kgm2", v.airframe.iyy_kgm2, "a moment of inertia");
  positive("airframe.izz_kgm2", v.airframe.izz_kgm2, "a moment of inertia");
  non_negative("payload.mass_kg", v.payload.mass_kg, "a mass");
  cylindrical("payload.cg", v.payload.cg);

  for (std::size_t i = 0; i < v.motor_types.size(); ++i)
    check_motor(v.motor_types[i], i, v.motor_types);
  if (v.stages.size() > 10)
    fail("stages", "has " + std::to_string(v.stages.size()) +
                       " stages; expected at most 10 (A1.2 item 54)");
  for (std::size_t i = 0; i < v.stages.size(); ++i)
    check_stage(v.stages[i], i, v.motor_types.size());

  finite("observer.x_m", v.observer.x_m);
  finite("observer.y_m", v.observer.y_m);
  finite("observer.z_m", v.observer.z_m);
  finite("observer.heading_deg", v.observer.psi_rad);

  check_symmetry(v);
}

}  // namespace balsim
