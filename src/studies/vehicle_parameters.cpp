// balsim — key paths of a vehicle file → the Vehicle's scalar fields, and the accessors compiled from
// them once per study (see dispersion.hpp).
// The names are the vehicle file's (docs/vehicle-format.md); *_deg and *_dps are degrees in
// the file and radians in the Vehicle.
#include <cctype>
#include <cstdlib>
#include <functional>
#include <map>
#include <numbers>
#include <type_traits>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/dispersion.hpp"

namespace balsim::studies {

namespace {

using Fields = std::map<std::string, double*>;

void point(Fields& f, const std::string& key, Cylindrical& c) {
  f[key + ".x_m"] = &c.x_m;
  f[key + ".r_m"] = &c.r_m;
  f[key + ".phi_deg"] = &c.phi_rad;
}

Fields launch_fields(LaunchSpec& l) {
  return {{"rail_length_m", &l.rail_length_m}, {"x_m", &l.x0_m},           {"y_m", &l.y0_m},
          {"altitude_m", &l.altitude_m},       {"u_mps", &l.u0_mps},        {"v_mps", &l.v0_mps},
          {"w_mps", &l.w0_mps},                {"elevation_deg", &l.theta0_rad}, {"azimuth_deg", &l.psi0_rad},
          {"roll_deg", &l.phi0_rad},           {"p_dps", &l.p0_radps},      {"q_dps", &l.q0_radps},
          {"r_dps", &l.r0_radps}};
}

Fields aero_fields(AeroSpec& a) {
  return {{"reference_diameter_m", &a.ref_diameter_m}, {"reference_area_m2", &a.ref_area_m2},
          {"fxcd", &a.fxcd}, {"fxcn", &a.fxcn}, {"dxcp_m", &a.dxcp_m}, {"clp", &a.clp}, {"cmq", &a.cmq},
          {"cnr", &a.cnr}, {"cl_delta", &a.cl_delta}, {"fin_cant_deg", &a.fin_cant_rad},
          {"pseudo_fin.cl_alpha", &a.pf_cl_alpha}, {"pseudo_fin.cant_deg", &a.pf_cant_rad},
          {"pseudo_fin.x_m", &a.pf_x_m}, {"pseudo_fin.phi_deg", &a.pf_phi_rad},
          {"pseudo_fin.efficiency", &a.pf_efficiency}};
}

Fields airframe_fields(Airframe& a) {
  Fields f{{"mass_kg", &a.mass_kg}, {"ixx_kgm2", &a.ixx_kgm2}, {"iyy_kgm2", &a.iyy_kgm2}, {"izz_kgm2", &a.izz_kgm2}};
  point(f, "cg", a.cg);
  return f;
}

Fields payload_fields(Payload& p) {
  Fields f{{"mass_kg", &p.mass_kg}};
  point(f, "cg", p.cg);
  return f;
}

Fields motor_fields(MotorType& m) {
  return {{"case_mass_kg", &m.case_mass_kg}, {"propellant_mass_kg", &m.propellant_mass_kg}, {"isp_s", &m.isp_s},
          {"thrust_factor", &m.thrust_factor}, {"time_factor", &m.time_factor}};
}

Fields stage_fields(Stage& s) {
  Fields f{{"ignition_time_s", &s.ignition_time_s}, {"theta_deg", &s.thrust_theta_rad},
           {"delta_deg", &s.thrust_delta_rad},      {"nozzle_torque_m", &s.nozzle_torque_m},
           {"plume_drag", &s.plume_drag},           {"plume_normal", &s.plume_normal},
           {"plume_cp", &s.plume_cp}};
  point(f, "thrust_point", s.thrust_point);
  point(f, "case_cg", s.case_cg);
  point(f, "propellant_cg", s.propellant_cg);
  return f;
}

Fields environment_fields(GravitySpec& g) { return {{"g0_mps2", &g.g0_mps2}, {"earth_radius_m", &g.r_earth_m}}; }

std::string known(const Fields& f) {
  std::string s;
  for (const auto& [k, p] : f) s += (s.empty() ? "" : ", ") + k;
  return s;
}

bool is_angle(const std::string& key) {
  const auto ends = [&](const char* suf) {
    const std::string s(suf);
    return key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0;
  };
  return ends("_deg") || ends("_dps");
}

/// "motors[2].isp_s" → ("motors", 2, "isp_s"); "motors.crv7.isp_s" → ("motors", name crv7).
struct Split {
  std::string section, element, rest;
  std::optional<std::size_t> index;
};

std::optional<Split> split(const std::string& path) {
  Split s;
  const std::size_t dot = path.find('.');
  const std::size_t br = path.find('[');
  if (br != std::string::npos && (dot == std::string::npos || br < dot)) {
    const std::size_t close = path.find(']', br);
    if (close == std::string::npos || close + 1 >= path.size() || path[close + 1] != '.') return std::nullopt;
    s.section = path.substr(0, br);
    const std::string num = path.substr(br + 1, close - br - 1);
    if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    s.index = static_cast<std::size_t>(std::strtoull(num.c_str(), nullptr, 10));
    s.rest = path.substr(close + 2);
    return s;
  }
  if (dot == std::string::npos) return std::nullopt;
  s.section = path.substr(0, dot);
  s.rest = path.substr(dot + 1);
  return s;
}

/// A resolved key path: the field, and the object its offset is taken from (the Vehicle, or
/// the motor type / stage element of a listed section).
struct Resolved {
  ParamRef ref;
  ParamAccessor::Base base = ParamAccessor::Base::Vehicle;
  std::size_t index = 0;
};

std::optional<Resolved> resolve(Vehicle& v, const std::string& path, std::string* why) {
  const auto fail = [&](const std::string& w) -> std::optional<Resolved> {
    if (why) *why = w;
    return std::nullopt;
  };
  const auto sp = split(path);
  if (!sp) return fail("not a key path; expected section.key or section[i].key");
  const auto leaf = [&](const Fields& f, const std::string& key, const std::string& where) -> std::optional<Resolved> {
    const auto it = f.find(key);
    if (it == f.end()) return fail("no numeric parameter '" + key + "' in " + where + "; expected one of: " + known(f));
    return Resolved{ParamRef{it->second, is_angle(key)}};
  };
  const bool listed = sp->section == "motors" || sp->section == "stages";
  if (!listed && sp->index) return fail("'" + sp->section + "' is not a list; expected " + sp->section + ".key");
  if (sp->section == "launch") return leaf(launch_fields(v.launch), sp->rest, "launch");
  if (sp->section == "aerodynamics") return leaf(aero_fields(v.aero), sp->rest, "aerodynamics");
  if (sp->section == "airframe") return leaf(airframe_fields(v.airframe), sp->rest, "airframe");
  if (sp->section == "payload") return leaf(payload_fields(v.payload), sp->rest, "payload");
  if (sp->section == "environment") return leaf(environment_fields(v.gravity), sp->rest, "environment");
  if (listed) {
    std::size_t idx = 0;
    std::string rest = sp->rest;
    const bool motors = sp->section == "motors";
    const std::size_t count = motors ? v.motor_types.size() : v.stages.size();
    if (sp->index) {
      idx = *sp->index;
    } else {  // by name: motors.<name>.key
      bool found = false;
      for (std::size_t i = 0; i < count && !found; ++i) {
        const std::string& name = motors ? v.motor_types[i].name : v.stages[i].name;
        if (rest.rfind(name + ".", 0) == 0) {
          idx = i;
          rest = rest.substr(name.size() + 1);
          found = true;
        }
      }
      if (!found) return fail("no " + sp->section + " entry named in '" + path + "'; expected " + sp->section +
                              "[i].key or " + sp->section + ".<name>.key");
    }
    if (idx >= count)
      return fail(sp->section + "[" + std::to_string(idx) + "] does not exist; the vehicle has " +
                  std::to_string(count) + " " + sp->section);
    const std::string where = indexed_key(sp->section, idx);
    auto r = motors ? leaf(motor_fields(v.motor_types[idx]), rest, where) : leaf(stage_fields(v.stages[idx]), rest, where);
    if (r) {
      r->base = motors ? ParamAccessor::Base::Motor : ParamAccessor::Base::Stage;
      r->index = idx;
    }
    return r;
  }
  return fail("unknown section '" + sp->section +
              "'; expected launch, environment, aerodynamics, airframe, payload, motors or stages");
}

/// The object an accessor's offset counts from.
template <class V>
auto* base_of(V& v, ParamAccessor::Base b, std::size_t i) {
  using C = std::conditional_t<std::is_const_v<V>, const char, char>;
  switch (b) {
    case ParamAccessor::Base::Motor: return reinterpret_cast<C*>(&v.motor_types[i]);
    case ParamAccessor::Base::Stage: return reinterpret_cast<C*>(&v.stages[i]);
    case ParamAccessor::Base::Vehicle: break;
  }
  return reinterpret_cast<C*>(&v);
}

}  // namespace

std::optional<ParamRef> resolve_parameter(Vehicle& v, const std::string& path, std::string* why) {
  const auto r = resolve(v, path, why);
  if (!r) return std::nullopt;
  return r->ref;
}

std::optional<ParamAccessor> compile_parameter(const Vehicle& v, const std::string& path, std::string* why) {
  Vehicle& m = const_cast<Vehicle&>(v);  // resolve only takes the field's address here
  const auto r = resolve(m, path, why);
  if (!r) return std::nullopt;
  ParamAccessor a;
  a.base = r->base;
  a.index = r->index;
  a.offset = reinterpret_cast<const char*>(r->ref.field) - base_of(v, r->base, r->index);
  a.angle = r->ref.angle;
  return a;
}

double& ParamAccessor::field(Vehicle& v) const {
  return *reinterpret_cast<double*>(base_of(v, base, index) + offset);
}

double ParamAccessor::field(const Vehicle& v) const {
  return *reinterpret_cast<const double*>(base_of(v, base, index) + offset);
}

double ParamAccessor::get(const Vehicle& v) const {
  return angle ? field(v) * (180.0 / std::numbers::pi) : field(v);
}

double get_parameter(const Vehicle& v, const std::string& path) {
  std::string why;
  const auto a = compile_parameter(v, path, &why);
  if (!a) throw InputError(path, why);
  return a->get(v);
}

void set_parameter(Vehicle& v, const std::string& path, double value) {
  std::string why;
  const auto r = resolve_parameter(v, path, &why);
  if (!r) throw InputError(path, why);
  *r->field = r->angle ? deg_to_rad(value) : value;
}

}  // namespace balsim::studies
