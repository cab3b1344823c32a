// balsim — internal: the vehicle loader's section readers shared between its files.
#pragma once

#include <string>

#include "balsim/model/vehicle.hpp"
#include "yaml_reader.hpp"

namespace balsim {

/// A cylindrical point {x_m (required), r_m, phi_deg} under `key` (required).
Cylindrical read_point(detail::MapReader& parent, const std::string& key);
/// `motors:` (map or list form); thrust_file paths relative to `base_dir`.
void read_motors(detail::MapReader& top, Vehicle& v, const std::string& base_dir);
/// `stages:`; motor names resolved against v.motor_types.
void read_stages(detail::MapReader& top, Vehicle& v);

}  // namespace balsim
