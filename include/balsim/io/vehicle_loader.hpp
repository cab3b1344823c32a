// balsim — load a vehicle from any supported input: a YAML vehicle file (.yaml/.yml) or a
// 1983 BALSIM card-image deck (.dat/.deck/.inp, SM 1081 A1.2), converted to SI.
#pragma once

#include <string>

#include "balsim/model/vehicle.hpp"

namespace balsim {

bool is_deck_path(const std::string& path);

/// The whole content of an input file; InputError (exit 2) "PATH: is a directory; expected
/// WHAT" or "cannot open the file" / "cannot read the file".
std::string read_input_file(const std::string& path, const std::string& what);

/// Loads and validates; throws InputError naming file, line (or card), key and expectation.
Vehicle load_vehicle(const std::string& path);

}  // namespace balsim
