// balsim — the YAML vehicle file (docs/vehicle-format.md documents every key).
//
// Units are carried in the key names (mass_kg, length_m, elevation_deg, rate_dps, thrust_N):
// SI everywhere except angles, which are degrees in the file and radians in the Vehicle.
// Aerodynamic coefficients are per radian.
//
// Loading checks the file completely: YAML syntax, unknown keys (with the closest known key
// suggested), missing required keys, wrong types, NaN/inf, table shapes, enum spellings,
// motor references, and then validate(Vehicle). Every problem is a balsim::InputError with
// the file, 1-based line:column, the key path (e.g. "stages[1].motor") and what was expected.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "balsim/io/source_map.hpp"
#include "balsim/model/vehicle.hpp"

namespace balsim {

/// One entry of the top-level `cases:` list (multi-case runs, docs/vehicle-format.md "cases"):
/// a name and a mapping of overrides. load_vehicle_file() checks only "a mapping with a
/// unique name"; parse_vehicle_case() applies and checks the overrides.
struct CaseSpec {
  std::string name;
  std::string overrides_yaml;  ///< the entry without `name`, re-emitted as a YAML mapping
  int line = 0;                ///< 1-based line of the entry in the vehicle file
};

/// A vehicle file: the vehicle plus what the file reserves for later use.
struct VehicleFile {
  Vehicle vehicle;
  std::vector<CaseSpec> cases;
  SourceMap where;  ///< every key's location (locates errors raised after reading)
};

/// Reads and checks a vehicle file. Relative thrust_file paths are resolved against the
/// directory of `path`. Vehicle::source = path.
Vehicle load_vehicle_yaml(const std::string& path);

/// Parses YAML text. `source_name` is used in messages and as Vehicle::source; relative
/// thrust_file paths are resolved against `base_dir` (the current directory when empty).
Vehicle parse_vehicle_yaml(const std::string& text, const std::string& source_name,
                           const std::string& base_dir);

/// As load_vehicle_yaml / parse_vehicle_yaml, also returning the reserved `cases:` list.
VehicleFile load_vehicle_file(const std::string& path);
VehicleFile parse_vehicle_file(const std::string& text, const std::string& source_name,
                               const std::string& base_dir);

/// The vehicle of case `index` (0-based) of the file's `cases:` list: the file with that
/// case's overrides deep-merged over it (mappings merged key by key, everything else — lists,
/// tables, scalars — replaced whole), then checked exactly like a whole file. Errors are
/// InputErrors located in the file; one at a key the case gives has the key path
/// `cases[i].<path>`, and every message names the case. Case names must also be usable as
/// directory names (letters, digits, ' ', '_', '-', '.', '+', '='; not starting with '.',
/// ' ' or '-'; at most 64 characters; not "cases.csv").
Vehicle parse_vehicle_case(const std::string& text, const std::string& source_name,
                           const std::string& base_dir, std::size_t index);

/// The file and every one of its cases, read once (linear in the number of cases and in the
/// file's size): `base` receives the file itself, the result has one VehicleFile per case
/// (as parse_vehicle_case; its `where` locates later errors in the case's terms).
std::vector<VehicleFile> parse_vehicle_cases(const std::string& text, const std::string& source_name,
                                             const std::string& base_dir, VehicleFile& base);

/// Writes `v` in the documented format (every key explicit, thrust tables inline, numbers in
/// shortest round-trip form), so that parse_vehicle_yaml(written) reproduces `v` field for
/// field. Angles are written in degrees chosen so that the load-time conversion gives back
/// the identical radian value whenever one exists (always, for a Vehicle that was loaded
/// from YAML); otherwise the nearest. `header_comment` lines are written as "# " comments.
void write_vehicle_yaml(const Vehicle& v, std::ostream& out,
                        const std::string& header_comment = "");

/// The load-time angle conversion (degrees → radians), exposed so callers and tests use
/// exactly the same arithmetic: deg * (π / 180).
double deg_to_rad(double deg);

}  // namespace balsim
