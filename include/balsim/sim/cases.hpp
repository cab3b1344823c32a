// balsim — multi-case runs (the 1983 program's NFIN cases; DRES SM 1081 A1.3 steps 2–3, 14–15).
//
//   YAML: the top-level `cases:` list, each case a mapping {name: …, <section>: {<key>: value}}
//         deep-merged over the base file (docs/vehicle-format.md, "cases"); no list = one case.
//   deck: NFIN cases. With NFIN > 1 case k gets the launch elevation that the listing's
//         subroutine INPUS sets (THETO = 45°, 50°, … 70° for k = 1…6; cases 7…NFIN keep 70°,
//         the value left in COMMON); NFIN = 1 flies the deck as punched.
// `balsim run` flies every case; the summary table of subroutine OUTAB (range, apogee, flight
// time, apogee time, max Mach, max dynamic pressure) is cases_csv() / outab_text().
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "balsim/io/source_map.hpp"
#include "balsim/legacy/deck.hpp"
#include "balsim/legacy/tables.hpp"
#include "balsim/model/vehicle.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim {

struct RunCase {
  std::string name;    ///< the case's name (its output directory when CaseSet::named)
  std::string origin;  ///< where it comes from, for messages: "cases[1], line 57", "INPUS shot 2: THETO = 50 deg"
  Vehicle vehicle;
  SourceMap where;     ///< locates errors raised after loading (checks of command-line overrides, the launch state)
};

struct CaseSet {
  std::vector<RunCase> cases;     ///< at least one
  bool named = false;             ///< the input defines cases (YAML `cases:`, deck NFIN > 1): one directory each
  std::optional<int> deck_ncout;  ///< a deck's NCOUT (A1.2 item 2), which picks the default tables and units
};

/// The launch elevation THETO [deg] of shot `shot` (1-based) as the listing's INPUS sets it:
/// 45 + 5 (shot − 1) for shots 1–6, else `previous_deg` (INPUS leaves THETO alone).
double inpus_elevation_deg(int shot, double previous_deg);

/// The cases of a deck: one (as punched) for NFIN = 1, else NFIN cases "case1".."caseN"
/// (zero-padded to the width of NFIN) with the INPUS elevations.
CaseSet deck_cases(const Deck& deck);

/// The cases of a YAML vehicle file's text: the base as the one unnamed case when the file has
/// no `cases:`, else one per entry (parse_vehicle_case). Throws InputError.
CaseSet yaml_cases(const std::string& text, const std::string& source_name, const std::string& base_dir);

/// Loads a vehicle file or deck (by extension, as load_vehicle) and all its cases; every case
/// is converted and checked before anything runs. Throws InputError.
CaseSet load_cases(const std::string& path);

/// NCOUT = IJ (A1.2 item 2) as subroutine OUTPU decodes it: the number of tables J (0 for
/// NCOUT < 0; at most 6) and the units (metric when NCOUT ≥ 10, NCONV = NCOUT/10 > 0).
int ncout_tables(int ncout);
UnitSystem ncout_units(int ncout);

/// One row of the summary table.
struct CaseOutcome {
  std::string name;
  FlightSummary summary;
};

/// cases.csv: case, status, range [m] (x_I downrange), apogee [m] (above sea level), flight
/// time [s], apogee time [s], max Mach [-], max dynamic pressure [Pa], cross range [m] (y_I),
/// ground range [m] (hypot of the two); full precision, SI.
std::string cases_csv(const std::vector<CaseOutcome>& rows);

/// The OUTAB summary table as text, in `u` (units in the header).
std::string outab_text(const std::vector<CaseOutcome>& rows, UnitSystem u);

}  // namespace balsim
