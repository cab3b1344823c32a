// balsim — the six printed tables of the 1983 program (subroutine OUTPU of DRES SM 1081
// listing A1.5; A1.4.5), as text: `balsim run --tables N` writes tables 1..N to tables.txt.
// docs/output-tables.md lists every column, its source and its units.
//
//   1 trajectory and aspect angles      TIME RANGE CROSS-R ALT VELOC ELEV AZIM U-DOT ASP-ELV ASP-AZ
//   2 attitude and rates                TIME THETA PSI PHI P Q R P-DOT Q-DOT R-DOT
//   3 aerodynamic angles, mass, cg, cp, wind (body axes)
//                                       TIME ALPHA BETA DYN.PRESS MACH WGHT C.G C.P WIND-X WIND-Y WIND-Z
//   4 forces and moments                TIME FX-AERO FY-AERO FZ-AERO FX-THR FY-THR FZ-THR
//                                            TX-AERO TY-AERO TZ-AERO TX-THR TY-THR TZ-THR
//   5 coupling and damping moments, wind (F_I)
//                                       TIME COUP-L COUP-M COUP-N DAMP-L DAMP-M DAMP-N WW1 WW2 WW3
//   6 mass properties                   TIME WEIGHT X-CG Y-CG Z-CG I-XX I-YY I-ZZ I-XY I-XZ I-YZ
//
// Values come from SixDof::evaluate at the recorded states (FlightResult::row_state): the
// first row (t = 0), every sample (the DELPT grid) and the last row; event rows are left out.
// Units: metric (SI, angles in degrees) or imperial (ft, ft/s, lb, lbf, slug·ft², lbf/ft²),
// exact conversion factors (the listing's 0.453, 1.354, 9.8065 are rounded).
#pragma once

#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim {

enum class UnitSystem { Metric, Imperial };

/// "metric" / "imperial".
const char* unit_system_name(UnitSystem u);

/// What a column measures; picks its unit and its imperial conversion.
enum class Dimension {
  Time, Length, Speed, Acceleration, Angle, AngularRate, AngularAcceleration, Pressure,
  Mass, Force, Moment, Inertia, Dimensionless
};

/// The unit label of a dimension, in the listing's style: "(M/S)", "(FT/S)", "(DEG/S2)", "(LB*FT)".
std::string unit_label(Dimension d, UnitSystem u);

/// The value of `si` (SI; angles in degrees) in unit system `u`. Exact factors: 1 ft = 0.3048 m,
/// 1 lb = 0.45359237 kg, 1 lbf = 4.4482216152605 N, 1 slug·ft² = 1 lbf·ft·s² = 1.3558179483314004 kg·m².
double to_units(double si, Dimension d, UnitSystem u);

struct TableColumn {
  std::string name;   ///< the listing's header (e.g. "CROSS-R")
  Dimension dim;
  std::string meaning;
};

struct OutputTable {
  int number = 0;       ///< 1..6
  std::string title;
  std::vector<TableColumn> columns;  ///< TIME first
};

inline constexpr int kOutputTables = 6;

/// The six tables' definitions, in order.
const std::vector<OutputTable>& output_tables();

/// Everything one table row needs: the flight point and the state derivatives.
struct TablePoint {
  FlightPoint fp;
  double udot = 0.0;               ///< u̇, the body x velocity component's derivative [m/s²] (UD)
  Vec3 wdot_B = Vec3::Zero();      ///< ṗ, q̇, ṙ of the body rates in F_B [rad/s²] (PD, QD, RD)
};

/// The table rows of a flight: re-evaluates the recorded states of the first row, the sample
/// rows and the last row. Throws std::invalid_argument when `r` has no recorded states.
std::vector<TablePoint> table_points(const SixDof& sys, const FlightResult& r);

/// The SI values (angles in degrees, rates in deg/s and deg/s²) of table `table`'s columns.
std::vector<double> table_values(int table, const TablePoint& p, const Vehicle& v);

/// tables.txt: a header naming vehicle, case and units, then tables 1..n_tables (1..6).
std::string tables_text(const SixDof& sys, const FlightResult& r, int n_tables, UnitSystem u,
                        const std::string& case_name = "");

}  // namespace balsim
