// balsim — the `dispersions:` section of a vehicle file, or of a file of its own
// (docs/dispersion.md). Every problem is an InputError with file:line:column, the key path
// (dispersions.parameters[3].normal.sigma) and what was expected.
#pragma once

#include <string>

#include "balsim/model/vehicle.hpp"
#include "balsim/studies/dispersion.hpp"

namespace balsim {

/// Reads the `dispersions:` section of YAML text (a vehicle file or a dispersion file; other
/// top-level keys are not looked at). Paths are resolved against `nominal`. Throws InputError
/// (also when the text has no `dispersions:` section).
studies::DispersionSpec parse_dispersions(const std::string& text, const std::string& source_name,
                                          const Vehicle& nominal);

/// The text of a file (InputError when it cannot be read).
std::string read_text_file(const std::string& path);

}  // namespace balsim
