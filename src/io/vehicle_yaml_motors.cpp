// balsim — YAML vehicle file: the `motors:` and `stages:` sections (docs/vehicle-format.md).
#include <algorithm>
#include <filesystem>
#include <optional>

#include "balsim/io/rasp_eng.hpp"
#include "vehicle_yaml_sections.hpp"

namespace balsim {

using detail::MapReader;
using detail::YamlContext;

namespace {
using opt = std::optional<double>;

std::string resolve(const std::string& base_dir, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

MotorType read_motor(MapReader& m, const std::string& name, const std::string& base_dir) {
  MotorType t;
  t.name = name;
  const bool inline_table = m.has("thrust"), file = m.has("thrust_file");
  if (inline_table == file)
    m.fail(inline_table ? "thrust_file" : "thrust",
           inline_table ? "both thrust and thrust_file given; expected exactly one of them"
                        : "missing thrust table; expected 'thrust: [[t_s, thrust_N], ...]' or "
                          "'thrust_file: <.eng or .csv file>'");
  std::optional<ThrustCurve> curve;
  if (inline_table) {
    for (const auto& r : m.rows("thrust", {"t_s", "thrust_N"}, 2)) {
      t.thrust.x.push_back(r[0]);
      t.thrust.y.push_back(r[1]);
    }
  } else {
    const std::string path = resolve(base_dir, m.string("thrust_file", std::nullopt));
    std::error_code ec;  // e.g. a name over the system's limit (ENAMETOOLONG): an input error
    const bool regular = std::filesystem::is_regular_file(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      m.fail("thrust_file", "cannot use '" + path + "': " + ec.message() +
                                "; expected a RASP .eng or CSV thrust file (a path relative to the vehicle file)");
    if (!regular)
      m.fail("thrust_file", "file '" + path + "' not found; expected a RASP .eng or CSV thrust "
                            "file (a path relative to the vehicle file)");
    m.ctx().record(m.canon("thrust"), m.mark_of("thrust_file"), m.display("thrust_file"));
    try {
      curve = read_thrust_file(path);  // its errors name the thrust file and its line ...
    } catch (const InputError& e) {    // ... and we add which key of which file read it
      const YAML::Mark at = m.mark_of("thrust_file");
      throw InputError(e.file(), e.line(), e.column(), e.key(),
                       problem_of(e) + " [thrust_file of " + m.display() + ", " + m.ctx().file() + ":" +
                           std::to_string(at.line + 1) + "]");
    }
    t.thrust.x = curve->t_s;
    t.thrust.y = curve->thrust_N;
  }
  const bool header = curve && curve->has_masses();
  if (header && !m.has("propellant_mass_kg"))
    m.ctx().record(m.canon("propellant_mass_kg"), m.mark_of("thrust_file"), m.display("thrust_file"));
  if (header && !m.has("case_mass_kg"))
    m.ctx().record(m.canon("case_mass_kg"), m.mark_of("thrust_file"), m.display("thrust_file"));
  const char* mass_what = "a mass [kg] (may be omitted only with a .eng thrust_file)";
  t.propellant_mass_kg = m.number("propellant_mass_kg", header ? opt(curve->propellant_mass_kg) : opt(), mass_what);
  t.case_mass_kg = m.number("case_mass_kg",
                            header ? opt(curve->total_mass_kg - curve->propellant_mass_kg) : opt(), mass_what);
  t.isp_s = m.number("isp_s", std::nullopt, "a specific impulse [s]");
  t.thrust_factor = m.number("thrust_factor", 1.0, "a factor on thrust (CTHR)");
  t.time_factor = m.number("time_factor", 1.0, "a factor on the table's time (CTHRT)");
  return t;
}

}  // namespace

void read_motors(MapReader& top, Vehicle& v, const std::string& base_dir) {
  if (!top.has("motors")) return;
  std::vector<std::string> keys{"case_mass_kg", "propellant_mass_kg", "isp_s", "thrust_factor",
                                "time_factor", "thrust", "thrust_file"};
  const YAML::Node n = top.value("motors");
  YamlContext& ctx = top.ctx();
  ctx.record("motors", top.mark_of("motors"), "motors");
  if (n.IsMap()) {  // motors: {name: {...}, ...}
    MapReader names = MapReader::any_keys(ctx, n, top.mark_of("motors"), "motors", "motors");
    std::size_t i = 0;
    for (const std::string& name : names.keys()) {
      const std::string canon = "motors[" + std::to_string(i++) + "]";
      MapReader m(ctx, names.value(name), names.mark_of(name), canon, "motors." + name, keys);
      ctx.record(canon + ".name", names.mark_of(name), "motors." + name);
      v.motor_types.push_back(read_motor(m, name, base_dir));
    }
  } else if (n.IsSequence()) {  // motors: [{name: ..., ...}, ...]
    keys.insert(keys.begin(), "name");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = "motors[" + std::to_string(i) + "]";
      MapReader m(ctx, n[i], n[i].Mark(), p, p, keys);
      const std::string name = m.string("name", std::nullopt);
      v.motor_types.push_back(read_motor(m, name, base_dir));
    }
  } else {
    top.fail("motors", "expected a mapping of named motor types (or a list with 'name' keys)");
  }
}

void read_stages(MapReader& top, Vehicle& v) {
  if (!top.has("stages")) return;
  const YAML::Node n = top.value("stages");
  YamlContext& ctx = top.ctx();
  if (!n.IsSequence()) top.fail("stages", "expected a list of stages");
  ctx.record("stages", top.mark_of("stages"), "stages");
  std::vector<std::string> motor_names;
  for (const auto& m : v.motor_types) motor_names.push_back(m.name);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = "stages[" + std::to_string(i) + "]";
    MapReader m(ctx, n[i], n[i].Mark(), p, p,
                {"name", "motor", "count", "ignition_time_s", "thrust_point", "theta_deg",
                 "delta_deg", "case_cg", "propellant_cg", "nozzle_torque_m", "plume_drag",
                 "plume_normal", "plume_cp", "failed", "burn_fraction"});
    Stage s;
    s.name = m.string("name", "stage" + std::to_string(i + 1));
    const std::string motor = m.string("motor", std::nullopt);
    const auto it = std::find(motor_names.begin(), motor_names.end(), motor);
    if (it == motor_names.end()) {
      const std::string near = detail::closest(motor, motor_names);
      m.fail("motor", "unknown motor '" + motor + "'" +
                          (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                          "; expected a motor defined under motors: " +
                          (motor_names.empty() ? "(none defined)" : detail::join(motor_names)));
    }
    s.motor_type = static_cast<int>(it - motor_names.begin());
    s.motor_count = m.integer("count", 1, "an integer number of motors, 1..3");
    s.ignition_time_s = m.number("ignition_time_s", std::nullopt, "an ignition time [s]");
    s.thrust_point = read_point(m, "thrust_point");
    s.thrust_theta_rad = m.angle("theta_deg", 0.0, "a thrust-axis angle theta_TH [deg]");
    s.thrust_delta_rad = m.angle("delta_deg", 0.0, "a thrust-axis angle delta_TH [deg]");
    s.case_cg = read_point(m, "case_cg");
    s.propellant_cg = read_point(m, "propellant_cg");
    s.nozzle_torque_m = m.number("nozzle_torque_m", 0.0, "a roll torque per unit thrust [m]");
    s.plume_drag = m.number("plume_drag", 1.0, "a factor on C_D while burning");
    s.plume_normal = m.number("plume_normal", 1.0, "a factor on C_N_alpha while burning");
    s.plume_cp = m.number("plume_cp", 1.0, "a factor on x_cp while burning");
    s.failed = m.boolean("failed", false);
    s.burn_fraction = m.number("burn_fraction", 1.0, "a fraction of the burn in (0, 1]");
    v.stages.push_back(s);
  }
}

}  // namespace balsim
