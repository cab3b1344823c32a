// balsim — key paths of a vehicle file → the Vehicle's scalar fields, and the accessors compiled from
// them once per study (see dispersion.hpp).
// The names are the vehicle file's (docs/vehicle-format.md); *_deg and *_dps are degrees in
// the file and radians in the Vehicle.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <numbers>
#include <span>
#include <string_view>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/dispersion.hpp"

namespace balsim::studies {

namespace {

/// One numeric key of a section: its name in the vehicle file and the Vehicle's double behind
/// it (element i of motor_types / stages for the listed sections; i unused elsewhere).
struct FieldDef {
  std::string_view name;
  ParamAccessor::Getter get;
};

// Captureless lambdas, one per key, so that an accessor is a plain function pointer: standard
// C++ for any Vehicle layout, no offsets into objects that are not standard-layout.
#define BALSIM_FIELD(key, expr) FieldDef{key, [](Vehicle& v, std::size_t i) -> double& { (void)i; return expr; }}
#define BALSIM_POINT(key, obj)                                                                     \
  BALSIM_FIELD(key ".x_m", obj.x_m), BALSIM_FIELD(key ".r_m", obj.r_m),                            \
      BALSIM_FIELD(key ".phi_deg", obj.phi_rad)

constexpr FieldDef kLaunch[] = {
    BALSIM_FIELD("rail_length_m", v.launch.rail_length_m), BALSIM_FIELD("x_m", v.launch.x0_m),
    BALSIM_FIELD("y_m", v.launch.y0_m),                     BALSIM_FIELD("altitude_m", v.launch.altitude_m),
    BALSIM_FIELD("u_mps", v.launch.u0_mps),                 BALSIM_FIELD("v_mps", v.launch.v0_mps),
    BALSIM_FIELD("w_mps", v.launch.w0_mps),                 BALSIM_FIELD("elevation_deg", v.launch.theta0_rad),
    BALSIM_FIELD("azimuth_deg", v.launch.psi0_rad),         BALSIM_FIELD("roll_deg", v.launch.phi0_rad),
    BALSIM_FIELD("p_dps", v.launch.p0_radps),               BALSIM_FIELD("q_dps", v.launch.q0_radps),
    BALSIM_FIELD("r_dps", v.launch.r0_radps)};

constexpr FieldDef kAero[] = {
    BALSIM_FIELD("reference_diameter_m", v.aero.ref_diameter_m), BALSIM_FIELD("reference_area_m2", v.aero.ref_area_m2),
    BALSIM_FIELD("fxcd", v.aero.fxcd),           BALSIM_FIELD("fxcn", v.aero.fxcn),
    BALSIM_FIELD("dxcp_m", v.aero.dxcp_m),       BALSIM_FIELD("clp", v.aero.clp),
    BALSIM_FIELD("cmq", v.aero.cmq),             BALSIM_FIELD("cnr", v.aero.cnr),
    BALSIM_FIELD("cl_delta", v.aero.cl_delta),   BALSIM_FIELD("fin_cant_deg", v.aero.fin_cant_rad),
    BALSIM_FIELD("pseudo_fin.cl_alpha", v.aero.pf_cl_alpha), BALSIM_FIELD("pseudo_fin.cant_deg", v.aero.pf_cant_rad),
    BALSIM_FIELD("pseudo_fin.x_m", v.aero.pf_x_m), BALSIM_FIELD("pseudo_fin.phi_deg", v.aero.pf_phi_rad),
    BALSIM_FIELD("pseudo_fin.efficiency", v.aero.pf_efficiency)};

constexpr FieldDef kAirframe[] = {BALSIM_FIELD("mass_kg", v.airframe.mass_kg), BALSIM_FIELD("ixx_kgm2", v.airframe.ixx_kgm2),
                                  BALSIM_FIELD("iyy_kgm2", v.airframe.iyy_kgm2), BALSIM_FIELD("izz_kgm2", v.airframe.izz_kgm2),
                                  BALSIM_POINT("cg", v.airframe.cg)};

constexpr FieldDef kPayload[] = {BALSIM_FIELD("mass_kg", v.payload.mass_kg), BALSIM_POINT("cg", v.payload.cg)};

constexpr FieldDef kMotor[] = {
    BALSIM_FIELD("case_mass_kg", v.motor_types[i].case_mass_kg),
    BALSIM_FIELD("propellant_mass_kg", v.motor_types[i].propellant_mass_kg),
    BALSIM_FIELD("isp_s", v.motor_types[i].isp_s), BALSIM_FIELD("thrust_factor", v.motor_types[i].thrust_factor),
    BALSIM_FIELD("time_factor", v.motor_types[i].time_factor)};

constexpr FieldDef kStage[] = {
    BALSIM_FIELD("ignition_time_s", v.stages[i].ignition_time_s), BALSIM_FIELD("theta_deg", v.stages[i].thrust_theta_rad),
    BALSIM_FIELD("delta_deg", v.stages[i].thrust_delta_rad),      BALSIM_FIELD("nozzle_torque_m", v.stages[i].nozzle_torque_m),
    BALSIM_FIELD("plume_drag", v.stages[i].plume_drag),           BALSIM_FIELD("plume_normal", v.stages[i].plume_normal),
    BALSIM_FIELD("plume_cp", v.stages[i].plume_cp),               BALSIM_POINT("thrust_point", v.stages[i].thrust_point),
    BALSIM_POINT("case_cg", v.stages[i].case_cg),                 BALSIM_POINT("propellant_cg", v.stages[i].propellant_cg)};

constexpr FieldDef kEnvironment[] = {BALSIM_FIELD("g0_mps2", v.gravity.g0_mps2),
                                     BALSIM_FIELD("earth_radius_m", v.gravity.r_earth_m)};

#undef BALSIM_POINT
#undef BALSIM_FIELD

using Fields = std::span<const FieldDef>;

/// The section's keys, sorted and comma-separated (the "expected one of" of a message).
std::string known(Fields f) {
  std::vector<std::string_view> names;
  for (const FieldDef& d : f) names.push_back(d.name);
  std::sort(names.begin(), names.end());
  std::string s;
  for (std::string_view n : names) s.append(s.empty() ? "" : ", ").append(n);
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

std::optional<ParamAccessor> resolve(const Vehicle& v, const std::string& path, std::string* why) {
  const auto fail = [&](const std::string& w) -> std::optional<ParamAccessor> {
    if (why) *why = w;
    return std::nullopt;
  };
  const auto sp = split(path);
  if (!sp) return fail("not a key path; expected section.key or section[i].key");
  const auto leaf = [&](Fields f, const std::string& key, const std::string& where,
                        std::size_t index = 0) -> std::optional<ParamAccessor> {
    for (const FieldDef& d : f)
      if (d.name == key) return ParamAccessor(d.get, index, is_angle(key));
    return fail("no numeric parameter '" + key + "' in " + where + "; expected one of: " + known(f));
  };
  const bool listed = sp->section == "motors" || sp->section == "stages";
  if (!listed && sp->index) return fail("'" + sp->section + "' is not a list; expected " + sp->section + ".key");
  if (sp->section == "launch") return leaf(kLaunch, sp->rest, "launch");
  if (sp->section == "aerodynamics") return leaf(kAero, sp->rest, "aerodynamics");
  if (sp->section == "airframe") return leaf(kAirframe, sp->rest, "airframe");
  if (sp->section == "payload") return leaf(kPayload, sp->rest, "payload");
  if (sp->section == "environment") return leaf(kEnvironment, sp->rest, "environment");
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
    return leaf(motors ? Fields(kMotor) : Fields(kStage), rest, where, idx);
  }
  return fail("unknown section '" + sp->section +
              "'; expected launch, environment, aerodynamics, airframe, payload, motors or stages");
}

}  // namespace

std::optional<ParamAccessor> compile_parameter(const Vehicle& v, const std::string& path, std::string* why) {
  return resolve(v, path, why);
}

double ParamAccessor::get(const Vehicle& v) const {
  return angle_ ? field(v) * (180.0 / std::numbers::pi) : field(v);
}

double get_parameter(const Vehicle& v, const std::string& path) {
  std::string why;
  const auto a = compile_parameter(v, path, &why);
  if (!a) throw InputError(path, why);
  return a->get(v);
}

void set_parameter(Vehicle& v, const std::string& path, double value) {
  std::string why;
  const auto a = compile_parameter(v, path, &why);
  if (!a) throw InputError(path, why);
  a->field(v) = a->angle() ? deg_to_rad(value) : value;
}

}  // namespace balsim::studies
