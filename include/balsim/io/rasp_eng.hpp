// balsim — thrust-curve files: RASP .eng and two-column CSV (docs/vehicle-format.md,
// "Thrust files").
//
// RASP .eng (the rocketry community's engine format):
//   ; comment lines (a ';' starts a comment anywhere on a line)
//   NAME DIAMETER_mm LENGTH_mm DELAYS PROPELLANT_kg TOTAL_kg MAKER     <- one header line
//   t_s thrust_N                                                       <- data lines
// Only single-motor files are read. RASP's convention is that thrust rises linearly from
// (0, 0) to the first point: (0, 0) is prepended when the first time is > 0.
//
// CSV: one row per point "t_s, thrust_N"; '#' starts a comment; a first row that is not
// numeric is a header and is skipped. The table must start at t = 0 (nothing is prepended).
//
// Both: times strictly increasing, thrusts >= 0, every number finite, at least 2 points
// (after prepending). Errors are InputError naming the thrust file and its line.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace balsim {

struct ThrustCurve {
  std::string source;              ///< file the curve came from
  // .eng header (empty / 0 for a CSV file)
  std::string name;                ///< motor designation
  double diameter_m = 0.0;         ///< header diameter (given in mm)
  double length_m = 0.0;           ///< header length (given in mm)
  std::string delays;              ///< header delay field, verbatim ("0", "3-5-7", "P")
  double propellant_mass_kg = 0.0; ///< header propellant mass
  double total_mass_kg = 0.0;      ///< header loaded motor mass
  std::string maker;
  bool prepended_origin = false;   ///< (0, 0) was added in front of the file's first point
  std::vector<double> t_s;         ///< starts at 0, strictly increasing
  std::vector<double> thrust_N;    ///< >= 0
  /// Whether the header supplied the masses (an .eng file: both > 0, total > propellant).
  bool has_masses() const { return propellant_mass_kg > 0 && total_mass_kg > propellant_mass_kg; }
};

/// Parses RASP .eng text; `source_name` appears in messages and ThrustCurve::source.
ThrustCurve parse_rasp_eng(std::istream& in, const std::string& source_name);
/// Parses two-column CSV text (t_s, thrust_N).
ThrustCurve parse_thrust_csv(std::istream& in, const std::string& source_name);
/// Reads a thrust file, choosing the format by extension: ".eng" (any case) → RASP,
/// ".csv" → CSV; anything else is an InputError.
ThrustCurve read_thrust_file(const std::string& path);

/// ∫ T dt by the trapezoidal rule (exact for the piecewise-linear curve) [N·s].
double total_impulse(const std::vector<double>& t_s, const std::vector<double>& thrust_N);

}  // namespace balsim
