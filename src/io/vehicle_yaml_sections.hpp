// balsim — internal: the vehicle loader's section readers shared between its files.
#pragma once

#include <string>

#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/model/vehicle.hpp"
#include "yaml_reader.hpp"

namespace balsim {

/// A cylindrical point {x_m (required), r_m, phi_deg} under `key` (required).
Cylindrical read_point(detail::MapReader& parent, const std::string& key);
/// `motors:` (map or list form); thrust_file paths relative to `base_dir`.
void read_motors(detail::MapReader& top, Vehicle& v, const std::string& base_dir);
/// `stages:`; motor names resolved against v.motor_types.
void read_stages(detail::MapReader& top, Vehicle& v);

/// YAML::Load with syntax errors as InputError (file:line:column).
YAML::Node load_yaml_document(const std::string& text, const std::string& source_name);
/// The whole vehicle-file check of parse_vehicle_file() on an already parsed document
/// (its nodes' marks locate the errors): used for the merged document of one case.
VehicleFile parse_vehicle_document(const YAML::Node& root, const std::string& source_name,
                                   const std::string& base_dir);

}  // namespace balsim
