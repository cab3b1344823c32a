// balsim — YAML vehicle file → Vehicle (docs/vehicle-format.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unordered_set>

#include "balsim/io/run_limits.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "vehicle_yaml_sections.hpp"
#include "yaml_reader.hpp"
#include "balsim/legacy/listing1983.hpp"

namespace balsim {

double deg_to_rad(double deg) { return deg * (std::numbers::pi / 180.0); }

using detail::MapReader;
using detail::Rows;
using detail::YamlContext;

Cylindrical read_point(MapReader& parent, const std::string& key) {
  static const std::vector<std::string> kPointKeys{"x_m", "r_m", "phi_deg"};
  auto m = parent.map(key, kPointKeys, true);
  Cylindrical c;
  c.x_m = m->number("x_m", std::nullopt, "an x position in F_R, rearward from the nose [m]");
  c.r_m = m->number("r_m", 0.0, "a radial distance from the axis [m]");
  c.phi_rad = m->angle("phi_deg", 0.0, "an angle about the axis [deg]");
  return c;
}

namespace {

/// `simulation.rtol` and `simulation.atol` (a number for every group, or a map by group).
void read_tolerances(MapReader& m, SimulationSpec& s) {
  const std::string range_r = "a relative tolerance > 0 and <= " + message_number(kMaxRtol);
  const std::string range_a = "an absolute tolerance > 0 and <= " + message_number(kMaxAtol) + " (SI units)";
  const auto tol = [](MapReader& r, const std::string& key, double hi, const std::string& what, double dflt) {
    const double x = r.number(key, dflt, what);
    if (!(x > 0.0 && x <= hi)) r.fail(key, "got " + message_number(x) + "; expected " + what);
    return x;
  };
  if (m.has("rtol")) s.rtol = tol(m, "rtol", kMaxRtol, range_r, 0.0);
  if (!m.has("atol")) return;
  if (!m.value("atol").IsMap()) {
    s.atol = AbsTolGroups::uniform(tol(m, "atol", kMaxAtol, range_a, 0.0));
    return;
  }
  auto a = m.map("atol", {"position_m", "velocity_mps", "rate_radps", "attitude", "propellant_kg"}, true);
  AbsTolGroups g;  // groups not given keep the integrators' default
  g.position_m = tol(*a, "position_m", kMaxAtol, range_a, g.position_m);
  g.velocity_mps = tol(*a, "velocity_mps", kMaxAtol, range_a, g.velocity_mps);
  g.rate_radps = tol(*a, "rate_radps", kMaxAtol, range_a, g.rate_radps);
  g.attitude = tol(*a, "attitude", kMaxAtol, range_a, g.attitude);
  g.propellant_kg = tol(*a, "propellant_kg", kMaxAtol, range_a, g.propellant_kg);
  s.atol = g;
}

void read_simulation(MapReader& top, SimulationSpec& s) {
  auto m = top.map("simulation", {"formulation", "attitude", "t_stop_s", "alt_stop_m",
                                  "sample_dt_s", "dt_burn_s", "dt_coast_s", "rtol", "atol"}, false);
  if (!m) return;
  s.formulation = static_cast<Formulation>(
      m->choice("formulation", {"general", "axisymmetric", "nonrolling"}, 0));
  s.attitude = static_cast<AttitudeRep>(m->choice("attitude", {"quaternion", "euler"}, 0));
  s.t_stop_s = m->number("t_stop_s", s.t_stop_s, "a time [s]");
  s.alt_stop_m = m->number("alt_stop_m", s.alt_stop_m, "a height above the launch point [m]");
  s.sample_dt_s = m->number("sample_dt_s", s.sample_dt_s, "an output interval [s]");
  s.dt_burn_s = m->number("dt_burn_s", s.dt_burn_s, "a step [s]");
  s.dt_coast_s = m->number("dt_coast_s", s.dt_coast_s, "a step [s]");
  read_tolerances(*m, s);
}

void read_launch(MapReader& top, LaunchSpec& l, EarthSpec& e) {
  auto m = top.map("launch", {"rail_length_m", "x_m", "y_m", "altitude_m", "u_mps", "v_mps",
                              "w_mps", "elevation_deg", "azimuth_deg", "roll_deg", "p_dps",
                              "q_dps", "r_dps", "latitude_deg", "longitude_deg"}, true);
  l.rail_length_m = m->number("rail_length_m", 0.0, "a rail length [m]");
  l.x0_m = m->number("x_m", 0.0, "a position [m]");
  l.y0_m = m->number("y_m", 0.0, "a position [m]");
  l.altitude_m = m->number("altitude_m", 0.0, "an altitude above sea level [m]");
  l.u0_mps = m->number("u_mps", 0.0, "a velocity [m/s]");
  l.v0_mps = m->number("v_mps", 0.0, "a velocity [m/s]");
  l.w0_mps = m->number("w_mps", 0.0, "a velocity [m/s]");
  l.theta0_rad = m->angle("elevation_deg", std::nullopt, "an elevation angle [deg]");
  l.psi0_rad = m->angle("azimuth_deg", 0.0, "an azimuth angle [deg]");
  l.phi0_rad = m->angle("roll_deg", 0.0, "a roll angle [deg]");
  l.p0_radps = m->angle("p_dps", 0.0, "a roll rate [deg/s]");
  l.q0_radps = m->angle("q_dps", 0.0, "a pitch rate [deg/s]");
  l.r0_radps = m->angle("r_dps", 0.0, "a yaw rate [deg/s]");
  // The launch site on the WGS-84 Earth (environment.earth: wgs84); ignored by the flat Earth.
  e.latitude_rad = m->angle("latitude_deg", 0.0, "a geodetic latitude [deg]");
  e.longitude_rad = m->angle("longitude_deg", 0.0, "a longitude [deg]");
}

void read_environment(MapReader& top, Vehicle& v) {
  auto m = top.map("environment", {"atmosphere", "atmosphere_deviations", "gravity", "g0_mps2",
                                   "earth_radius_m", "wind", "wind_from", "earth", "earth_gravity", "j2",
                                   "listing_density_factor", "listing_sound_factor"}, false);
  if (!m) return;
  v.atmosphere.model = static_cast<AtmosphereModel>(m->choice("atmosphere", {"us1976", "legacy1962"}, 0));
  for (const auto& r : m->rows("atmosphere_deviations", {"alt_m", "dT_pct", "dp_pct"}, 0)) {
    v.atmosphere.dev_alt_m.push_back(r[0]);
    v.atmosphere.dev_temperature_pct.push_back(r[1]);
    v.atmosphere.dev_pressure_pct.push_back(r[2]);
  }
  // A deck with NALTA = 1 (docs/vehicle-format.md): the listing's RHFCT and VSFCT, used only with
  // physics: listing1983 (switch nalta1_factors); both or neither, each > 0.
  const bool rho_f = m->has("listing_density_factor"), a_f = m->has("listing_sound_factor");
  if (rho_f != a_f)
    m->fail(rho_f ? "listing_density_factor" : "listing_sound_factor",
            "given without its partner; expected both listing_density_factor and listing_sound_factor (NALTA = 1)");
  const std::pair<const char*, double*> factors[] = {{"listing_density_factor", &v.atmosphere.listing_density_factor},
                                                     {"listing_sound_factor", &v.atmosphere.listing_sound_factor}};
  for (const auto& [key, out] : factors) {
    if (!m->has(key)) continue;
    *out = m->number(key, std::nullopt, "a factor [-]");
    if (!(*out > 0.0)) m->fail(key, "got " + message_number(*out) + "; expected a factor > 0");
  }
  v.gravity.model = static_cast<GravityModel>(m->choice("gravity", {"inverse_square", "constant"}, 0));
  v.gravity.g0_mps2 = m->number("g0_mps2", v.gravity.g0_mps2, "an acceleration [m/s^2]");
  v.gravity.r_earth_m = m->number("earth_radius_m", v.gravity.r_earth_m, "a radius [m]");
  v.earth.model = static_cast<EarthModel>(m->choice("earth", {"flat", "wgs84"}, 0));
  v.earth.gravity = static_cast<EarthGravity>(m->choice("earth_gravity", {"normal", "j2"}, 0));
  v.earth.j2 = m->number("j2", v.earth.j2, "the J2 zonal coefficient [-]");
  for (const auto& r : m->rows("wind", {"alt_m", "w1_mps", "w2_mps", "w3_mps"}, 0)) {
    v.wind.alt_m.push_back(r[0]);
    v.wind.w1_mps.push_back(r[1]);
    v.wind.w2_mps.push_back(r[2]);
    v.wind.w3_mps.push_back(r[3]);
  }
  // The meteorological form: the direction the wind blows FROM, measured as azimuth_deg is (from
  // +x_I toward +y_I, clockwise seen from above), and its speed; horizontal. The air moves toward
  // from_deg + 180°: W1 = −speed·cos(from), W2 = −speed·sin(from), W3 = 0 (docs/vehicle-format.md).
  if (m->has("wind_from") && !v.wind.alt_m.empty())
    m->fail("wind_from", "both wind and wind_from are given; expected one of them");
  for (const auto& r : m->rows("wind_from", {"alt_m", "from_deg", "speed_mps"}, 0)) {
    const double from = deg_to_rad(r[1]);
    v.wind.alt_m.push_back(r[0]);
    v.wind.w1_mps.push_back(-r[2] * std::cos(from));
    v.wind.w2_mps.push_back(-r[2] * std::sin(from));
    v.wind.w3_mps.push_back(0.0);
  }
}

void read_mach_table(MapReader& aero, AeroSpec& a) {
  auto t = aero.map("mach_table", {"columns", "rows"}, true);
  YamlContext& ctx = t->ctx();
  const std::vector<std::string> known{"mach", "cd", "cn_alpha", "cn_beta", "xcp_m"};
  if (!t->has("columns")) t->missing("columns", "a list naming the columns, e.g. [" + detail::join(known) + "]");
  const YAML::Node cols = t->value("columns");
  if (!cols.IsSequence()) t->fail("columns", "expected a list of column names from: " + detail::join(known));
  std::vector<std::string> names;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::string c = cols[i].IsScalar() ? cols[i].Scalar() : "";
    const std::string key = t->display("columns") + "[" + std::to_string(i) + "]";
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      const std::string near = detail::closest(c, known);
      ctx.fail(cols[i].Mark(), key, "unknown column '" + c + "'" +
                                         (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                                         "; expected one of: " + detail::join(known));
    }
    if (std::find(names.begin(), names.end(), c) != names.end())
      ctx.fail(cols[i].Mark(), key, "column '" + c + "' given twice; expected each column once");
    names.push_back(c);
  }
  for (const char* need : {"mach", "cd", "cn_alpha", "xcp_m"})
    if (std::find(names.begin(), names.end(), need) == names.end())
      t->fail("columns", std::string("no '") + need + "' column; expected columns mach, cd, "
                         "cn_alpha, xcp_m and optionally cn_beta");
  if (!t->has("rows")) t->missing("rows", "a list of rows [" + detail::join(names) + "]");
  const Rows rows = t->rows("rows", names, 2);
  auto col = [&](const char* name) {
    std::vector<double> out;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return out;
    for (const auto& r : rows) out.push_back(r[static_cast<std::size_t>(it - names.begin())]);
    return out;
  };
  a.mach = col("mach");
  a.cd = col("cd");
  a.cn_alpha = col("cn_alpha");
  a.cn_beta = col("cn_beta");
  a.xcp_m = col("xcp_m");
}

void read_aero(MapReader& top, AeroSpec& a) {
  auto m = top.map("aerodynamics", {"reference_diameter_m", "reference_area_m2", "mach_table",
                                    "fxcd", "fxcn", "dxcp_m", "clp", "cmq", "cnr", "cl_delta",
                                    "fin_cant_deg", "pseudo_fin", "drag_axis", "clp_length_m",
                                    "cmq_length_m", "cnr_length_m", "clr", "cnp"}, true);
  a.ref_diameter_m = m->number("reference_diameter_m", std::nullopt, "a reference diameter [m]");
  a.ref_area_m2 = m->number("reference_area_m2", std::numbers::pi / 4 * a.ref_diameter_m * a.ref_diameter_m,
                            "a reference area [m^2]");
  read_mach_table(*m, a);
  a.drag_axis = static_cast<DragAxis>(m->choice("drag_axis", {"body", "airspeed"}, 0));
  a.fxcd = m->number("fxcd", 1.0, "a factor on C_D");
  a.fxcn = m->number("fxcn", 1.0, "a factor on C_N_alpha");
  a.dxcp_m = m->number("dxcp_m", 0.0, "a shift of the centre of pressure [m]");
  a.clp = m->number("clp", std::nullopt, "the roll-damping derivative C_lp [1/rad]");
  a.cmq = m->number("cmq", std::nullopt, "the pitch-damping derivative C_mq [1/rad]");
  a.cnr = m->number("cnr", a.cmq, "the yaw-damping derivative C_nr [1/rad]");
  // Each damping term's own reference length (default: reference_diameter_m) and the cross terms.
  for (auto [key, len] : {std::pair{"clp_length_m", &a.clp_length_m}, std::pair{"cmq_length_m", &a.cmq_length_m},
                          std::pair{"cnr_length_m", &a.cnr_length_m}})
    if (m->has(key)) *len = m->number(key, std::nullopt, "a reference length of a damping term [m]");
  a.clr = m->number("clr", 0.0, "the roll moment due to yaw rate C_lr [1/rad]");
  a.cnp = m->number("cnp", 0.0, "the yaw moment due to roll rate C_np [1/rad]");
  a.cl_delta = m->number("cl_delta", 0.0, "the fin-cant roll derivative C_l_delta [1/rad]");
  a.fin_cant_rad = m->angle("fin_cant_deg", 0.0, "a fin cant angle [deg]");
  if (auto pf = m->map("pseudo_fin", {"cl_alpha", "cant_deg", "x_m", "phi_deg", "efficiency"}, false)) {
    a.pf_cl_alpha = pf->number("cl_alpha", std::nullopt, "the pseudo fin's lift slope [1/rad]");
    a.pf_cant_rad = pf->angle("cant_deg", 0.0, "a cant angle [deg]");
    a.pf_x_m = pf->number("x_m", std::nullopt, "the pseudo fin's x_ac in F_R [m]");
    a.pf_phi_rad = pf->angle("phi_deg", 0.0, "an angle about the axis [deg]");
    a.pf_efficiency = pf->number("efficiency", 1.0, "an efficiency factor e_fin");
  }
}

void read_airframe(MapReader& top, Vehicle& v) {
  auto m = top.map("airframe", {"mass_kg", "cg", "ixx_kgm2", "iyy_kgm2", "izz_kgm2"}, true);
  v.airframe.mass_kg = m->number("mass_kg", std::nullopt, "a mass [kg]");
  v.airframe.cg = read_point(*m, "cg");
  v.airframe.ixx_kgm2 = m->number("ixx_kgm2", std::nullopt, "a moment of inertia [kg m^2]");
  v.airframe.iyy_kgm2 = m->number("iyy_kgm2", std::nullopt, "a moment of inertia [kg m^2]");
  v.airframe.izz_kgm2 = m->number("izz_kgm2", v.airframe.iyy_kgm2, "a moment of inertia [kg m^2]");
  if (auto p = top.map("payload", {"mass_kg", "cg"}, false)) {
    v.payload.mass_kg = p->number("mass_kg", std::nullopt, "a mass [kg] (0: no payload)");
    v.payload.cg = read_point(*p, "cg");
  }
}

void read_observer(MapReader& top, ObserverSpec& o) {
  auto m = top.map("observer", {"x_m", "y_m", "z_m", "heading_deg"}, false);
  if (!m) return;
  o.x_m = m->number("x_m", o.x_m, "a position in F_I [m]");
  o.y_m = m->number("y_m", o.y_m, "a position in F_I [m]");
  o.z_m = m->number("z_m", o.z_m, "a position in F_I [m] (z down)");
  o.psi_rad = m->angle("heading_deg", o.psi_rad, "a heading [deg]");
}

std::vector<CaseSpec> read_cases(MapReader& top) {
  std::vector<CaseSpec> out;
  if (!top.has("cases")) return out;
  const YAML::Node n = top.value("cases");
  if (!n.IsSequence()) top.fail("cases", "expected a list of {name: ..., <overrides>}");
  std::unordered_set<std::string> names;  // linear in the number of cases
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = "cases[" + std::to_string(i) + "]";
    MapReader c = MapReader::any_keys(top.ctx(), n[i], n[i].Mark(), p, p);
    CaseSpec cs;
    cs.name = c.string("name", std::nullopt);
    if (!names.insert(cs.name).second)
      c.fail("name", "case '" + cs.name + "' given twice; expected unique names");
    // Emitted key by key: inserting the file's nodes into a new map would make yaml-cpp copy
    // every node of the file into it (O(file) per case, O(N^2) for N cases).
    YAML::Emitter rest;
    rest << YAML::BeginMap;
    for (const std::string& k : c.keys())
      if (k != "name") rest << YAML::Key << k << YAML::Value << c.value(k);
    rest << YAML::EndMap;
    cs.overrides_yaml = rest.c_str();
    cs.line = n[i].Mark().line + 1;
    out.push_back(std::move(cs));
  }
  return out;
}

}  // namespace

VehicleFile parse_vehicle_file(const std::string& text, const std::string& source_name,
                               const std::string& base_dir) {
  return parse_vehicle_document(load_yaml_document(text, source_name), source_name, base_dir);
}

VehicleFile parse_vehicle_document(const YAML::Node& root, const std::string& source_name,
                                   const std::string& base_dir) {
  YamlContext ctx(source_name);
  if (!root.IsMap())
    ctx.fail(root.IsNull() ? YAML::Mark() : root.Mark(), "",
             "the document is not a mapping; expected top-level keys name, launch, "
             "aerodynamics, airframe, motors, stages, ...");
  MapReader top(ctx, root, YAML::Mark(), "", "",
                {"format_version", "name", "physics", "simulation", "launch", "environment", "aerodynamics",
                 "airframe", "payload", "motors", "stages", "observer", "cases",
                 "dispersions"});  // dispersions: read by balsim montecarlo (io/dispersion_yaml.hpp)
  if (top.has("format_version") && top.integer("format_version", 1, "the integer 1") != 1)
    top.fail("format_version", "unsupported version; expected 1");
  VehicleFile out;
  Vehicle& v = out.vehicle;
  v.source = source_name;
  v.name = top.string("name", std::nullopt);
  read_simulation(top, v.sim);
  read_launch(top, v.launch, v.earth);
  read_environment(top, v);
  read_aero(top, v.aero);
  read_airframe(top, v);
  read_motors(top, v, base_dir);
  read_stages(top, v);
  read_observer(top, v.observer);
  out.cases = read_cases(top);
  // physics: listing1983 — the 1983 listing's physics switches (docs/legacy.md §5).
  if (top.choice("physics", {"balsim", "listing1983"}, 0) == 1) apply_listing1983(v);
  try {
    validate(v);
    check_run_limits(v.sim);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    ctx.relocate(e);
  }
  out.where = ctx.source_map();
  return out;
}

Vehicle parse_vehicle_yaml(const std::string& text, const std::string& source_name,
                           const std::string& base_dir) {
  return parse_vehicle_file(text, source_name, base_dir).vehicle;
}

std::string read_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, 0, "", "is a directory; expected " + what);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, 0, "", "cannot open the file; expected " + what);
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw InputError(path, 0, 0, "", "cannot read the file; expected " + what);
  return ss.str();
}

VehicleFile load_vehicle_file(const std::string& path) {
  return parse_vehicle_file(read_input_file(path, "a vehicle file"), path,
                            std::filesystem::path(path).parent_path().string());
}

Vehicle load_vehicle_yaml(const std::string& path) { return load_vehicle_file(path).vehicle; }

}  // namespace balsim
