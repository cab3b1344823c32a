// balsim — Vehicle → YAML vehicle file (docs/vehicle-format.md). Every key is written
// explicitly, numbers in shortest round-trip form, so parse(write(v)) reproduces v.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "balsim/io/vehicle_yaml.hpp"
#include "number_text.hpp"

namespace balsim {
namespace {

using detail::shortest;

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

/// Degrees text whose deg_to_rad() is exactly `rad` when such a double exists (the shortest
/// such text), else the nearest. Candidates: the ulps around rad·180/π.
std::string deg_text(double rad) {
  const double d0 = rad * (180.0 / std::numbers::pi);
  if (!std::isfinite(d0)) return shortest(d0);  // an invalid vehicle: written as is
  std::string best = shortest(d0);  // rad·180/π itself first (keeps the sign of zero)
  double best_err = std::abs(deg_to_rad(d0) - rad);
  double lo = d0, hi = d0;
  for (int k = 0; k < 12; ++k) {
    lo = std::nextafter(lo, -INFINITY);
    hi = std::nextafter(hi, INFINITY);
  }
  for (double d = lo;; d = std::nextafter(d, INFINITY)) {
    const double err = std::abs(deg_to_rad(d) - rad);
    const std::string s = shortest(d);
    if (err < best_err || (err == best_err && s.size() < best.size())) best_err = err, best = s;
    if (d >= hi) break;
  }
  return best;
}

class Writer {
 public:
  explicit Writer(std::ostream& o) : out_(o) {}
  void section(const std::string& name) { out_ << name << ":\n"; }
  void num(int indent, const std::string& key, double v) { line(indent, key, shortest(v)); }
  void deg(int indent, const std::string& key, double rad) { line(indent, key, deg_text(rad)); }
  void str(int indent, const std::string& key, const std::string& v) { line(indent, key, quote(v)); }
  void line(int indent, const std::string& key, const std::string& v) {
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << key << ":" << (v.empty() ? "" : " ")
         << v << "\n";
  }
  void point(int indent, const std::string& key, const Cylindrical& c) {
    line(indent, key, "{x_m: " + shortest(c.x_m) + ", r_m: " + shortest(c.r_m) +
                          ", phi_deg: " + deg_text(c.phi_rad) + "}");
  }
  /// rows [c0[i], c1[i], ...]; "[]" when there are none.
  void rows(int indent, const std::string& key, const std::vector<const std::vector<double>*>& cols) {
    const std::size_t n = cols.empty() ? 0 : cols[0]->size();
    if (n == 0) return line(indent, key, "[]");
    out_ << std::string(static_cast<std::size_t>(indent), ' ') << key << ":\n";
    for (std::size_t i = 0; i < n; ++i) {
      out_ << std::string(static_cast<std::size_t>(indent) + 2, ' ') << "- [";
      for (std::size_t j = 0; j < cols.size(); ++j)
        out_ << (j ? ", " : "") << (i < cols[j]->size() ? shortest((*cols[j])[i]) : "0");
      out_ << "]\n";
    }
  }

 private:
  std::ostream& out_;
};

}  // namespace

void write_vehicle_yaml(const Vehicle& v, std::ostream& out, const std::string& header_comment) {
  if (!header_comment.empty()) {
    std::istringstream hs(header_comment);
    for (std::string l; std::getline(hs, l);) {
      if (l.rfind("#", 0) == 0) out << l << "\n";
      else out << "# " << l << "\n";
    }
  }
  Writer w(out);
  w.line(0, "format_version", "1");
  w.str(0, "name", v.name);

  static const char* const kForm[] = {"general", "axisymmetric", "nonrolling"};
  static const char* const kAtt[] = {"quaternion", "euler"};
  w.section("simulation");
  w.line(2, "formulation", kForm[static_cast<int>(v.sim.formulation)]);
  w.line(2, "attitude", kAtt[static_cast<int>(v.sim.attitude)]);
  w.num(2, "t_stop_s", v.sim.t_stop_s);
  w.num(2, "alt_stop_m", v.sim.alt_stop_m);
  w.num(2, "sample_dt_s", v.sim.sample_dt_s);
  w.num(2, "dt_burn_s", v.sim.dt_burn_s);
  w.num(2, "dt_coast_s", v.sim.dt_coast_s);
  if (v.sim.rtol) w.num(2, "rtol", *v.sim.rtol);
  if (v.sim.atol) {
    w.line(2, "atol", "");
    w.num(4, "position_m", v.sim.atol->position_m);
    w.num(4, "velocity_mps", v.sim.atol->velocity_mps);
    w.num(4, "rate_radps", v.sim.atol->rate_radps);
    w.num(4, "attitude", v.sim.atol->attitude);
    w.num(4, "propellant_kg", v.sim.atol->propellant_kg);
  }

  const LaunchSpec& l = v.launch;
  w.section("launch");
  w.num(2, "rail_length_m", l.rail_length_m);
  w.num(2, "x_m", l.x0_m);
  w.num(2, "y_m", l.y0_m);
  w.num(2, "altitude_m", l.altitude_m);
  w.num(2, "u_mps", l.u0_mps);
  w.num(2, "v_mps", l.v0_mps);
  w.num(2, "w_mps", l.w0_mps);
  w.deg(2, "elevation_deg", l.theta0_rad);
  w.deg(2, "azimuth_deg", l.psi0_rad);
  w.deg(2, "roll_deg", l.phi0_rad);
  w.deg(2, "p_dps", l.p0_radps);
  w.deg(2, "q_dps", l.q0_radps);
  w.deg(2, "r_dps", l.r0_radps);
  if (v.earth.model == EarthModel::Wgs84) {
    w.deg(2, "latitude_deg", v.earth.latitude_rad);
    w.deg(2, "longitude_deg", v.earth.longitude_rad);
  }

  w.section("environment");
  w.line(2, "atmosphere", v.atmosphere.model == AtmosphereModel::US1976 ? "us1976" : "legacy1962");
  w.rows(2, "atmosphere_deviations", {&v.atmosphere.dev_alt_m, &v.atmosphere.dev_temperature_pct,
                                      &v.atmosphere.dev_pressure_pct});
  if (v.atmosphere.listing_density_factor > 0.0) {  // a NALTA = 1 deck: the listing's RHFCT, VSFCT
    w.num(2, "listing_density_factor", v.atmosphere.listing_density_factor);
    w.num(2, "listing_sound_factor", v.atmosphere.listing_sound_factor);
  }
  w.line(2, "gravity", v.gravity.model == GravityModel::InverseSquare ? "inverse_square" : "constant");
  w.num(2, "g0_mps2", v.gravity.g0_mps2);
  w.num(2, "earth_radius_m", v.gravity.r_earth_m);
  if (v.earth.model == EarthModel::Wgs84) {  // written only when not the default flat Earth
    w.line(2, "earth", "wgs84");
    w.line(2, "earth_gravity", v.earth.gravity == EarthGravity::J2 ? "j2" : "normal");
    w.num(2, "j2", v.earth.j2);
  }
  w.rows(2, "wind", {&v.wind.alt_m, &v.wind.w1_mps, &v.wind.w2_mps, &v.wind.w3_mps});

  const AeroSpec& a = v.aero;
  w.section("aerodynamics");
  w.num(2, "reference_diameter_m", a.ref_diameter_m);
  w.num(2, "reference_area_m2", a.ref_area_m2);
  w.line(2, "mach_table", "");
  const bool beta = !a.cn_beta.empty();
  w.line(4, "columns", beta ? "[mach, cd, cn_alpha, cn_beta, xcp_m]" : "[mach, cd, cn_alpha, xcp_m]");
  if (beta) w.rows(4, "rows", {&a.mach, &a.cd, &a.cn_alpha, &a.cn_beta, &a.xcp_m});
  else w.rows(4, "rows", {&a.mach, &a.cd, &a.cn_alpha, &a.xcp_m});
  w.line(2, "drag_axis", a.drag_axis == DragAxis::Airspeed ? "airspeed" : "body");
  w.num(2, "fxcd", a.fxcd);
  w.num(2, "fxcn", a.fxcn);
  w.num(2, "dxcp_m", a.dxcp_m);
  w.num(2, "clp", a.clp);
  w.num(2, "cmq", a.cmq);
  w.num(2, "cnr", a.cnr);
  if (a.clp_length_m) w.num(2, "clp_length_m", *a.clp_length_m);  // written only when given
  if (a.cmq_length_m) w.num(2, "cmq_length_m", *a.cmq_length_m);
  if (a.cnr_length_m) w.num(2, "cnr_length_m", *a.cnr_length_m);
  if (a.clr != 0) w.num(2, "clr", a.clr);
  if (a.cnp != 0) w.num(2, "cnp", a.cnp);
  w.num(2, "cl_delta", a.cl_delta);
  w.deg(2, "fin_cant_deg", a.fin_cant_rad);
  if (a.pf_cl_alpha != 0 || a.pf_cant_rad != 0 || a.pf_x_m != 0 || a.pf_phi_rad != 0 ||
      a.pf_efficiency != 0) {
    w.line(2, "pseudo_fin", "");
    w.num(4, "cl_alpha", a.pf_cl_alpha);
    w.deg(4, "cant_deg", a.pf_cant_rad);
    w.num(4, "x_m", a.pf_x_m);
    w.deg(4, "phi_deg", a.pf_phi_rad);
    w.num(4, "efficiency", a.pf_efficiency);
  }

  w.section("airframe");
  w.num(2, "mass_kg", v.airframe.mass_kg);
  w.point(2, "cg", v.airframe.cg);
  w.num(2, "ixx_kgm2", v.airframe.ixx_kgm2);
  w.num(2, "iyy_kgm2", v.airframe.iyy_kgm2);
  w.num(2, "izz_kgm2", v.airframe.izz_kgm2);
  w.section("payload");
  w.num(2, "mass_kg", v.payload.mass_kg);
  w.point(2, "cg", v.payload.cg);

  if (v.motor_types.empty()) w.line(0, "motors", "{}");
  else w.section("motors");
  for (const MotorType& m : v.motor_types) {
    w.line(2, quote(m.name), "");
    w.num(4, "case_mass_kg", m.case_mass_kg);
    w.num(4, "propellant_mass_kg", m.propellant_mass_kg);
    w.num(4, "isp_s", m.isp_s);
    w.num(4, "thrust_factor", m.thrust_factor);
    w.num(4, "time_factor", m.time_factor);
    w.rows(4, "thrust", {&m.thrust.x, &m.thrust.y});
  }

  if (v.stages.empty()) w.line(0, "stages", "[]");
  else w.section("stages");
  for (const Stage& s : v.stages) {
    out << "  - name: " << quote(s.name) << "\n";
    const bool ok = s.motor_type >= 0 && static_cast<std::size_t>(s.motor_type) < v.motor_types.size();
    w.str(4, "motor", ok ? v.motor_types[static_cast<std::size_t>(s.motor_type)].name : "");
    w.line(4, "count", std::to_string(s.motor_count));
    w.num(4, "ignition_time_s", s.ignition_time_s);
    w.point(4, "thrust_point", s.thrust_point);
    w.deg(4, "theta_deg", s.thrust_theta_rad);
    w.deg(4, "delta_deg", s.thrust_delta_rad);
    w.point(4, "case_cg", s.case_cg);
    w.point(4, "propellant_cg", s.propellant_cg);
    w.num(4, "nozzle_torque_m", s.nozzle_torque_m);
    w.num(4, "plume_drag", s.plume_drag);
    w.num(4, "plume_normal", s.plume_normal);
    w.num(4, "plume_cp", s.plume_cp);
    w.line(4, "failed", s.failed ? "true" : "false");
    if (s.burn_fraction != 1.0) w.num(4, "burn_fraction", s.burn_fraction);
  }

  w.section("observer");
  w.num(2, "x_m", v.observer.x_m);
  w.num(2, "y_m", v.observer.y_m);
  w.num(2, "z_m", v.observer.z_m);
  w.deg(2, "heading_deg", v.observer.psi_rad);
}

}  // namespace balsim
