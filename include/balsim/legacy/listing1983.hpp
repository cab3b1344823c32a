// balsim — `physics: listing1983`: fly a vehicle with the 1983 listing's physics (the switches of
// legacy/listing_physics.hpp). docs/legacy.md §5.
#pragma once

#include <string>

#include "balsim/legacy/listing_physics.hpp"
#include "balsim/model/vehicle.hpp"

namespace balsim {

/// Sets v.listing = `switches` and applies the data switches once: five_digit_constants rescales
/// the SI values that the listing converts with CNVGR, CNVRG and GRVO (below); with
/// imperial_atmosphere the atmosphere is the listing's troposphere (Legacy1962 formulas with the
/// ATMOS constants) and gravity G = 32.1741·R² ft/s² with RE = 20855531 ft. A vehicle whose
/// switches are already set is left as it is (applying twice changes nothing).
void apply_listing1983(Vehicle& v, const ListingPhysics& switches = ListingPhysics::all());

/// "balsim" → false, "listing1983" → true; anything else is an InputError at `key`.
bool parse_physics_name(const std::string& name, const std::string& key);

}  // namespace balsim
