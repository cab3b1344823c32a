// balsim — the OUTPU tables (see include/balsim/legacy/tables.hpp and docs/output-tables.md).
#include "balsim/legacy/tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace balsim {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
// Exact definitions (NIST SP 811): the listing's DATA statements round them (S = 1.354,
// P = .453, F = .3048, 9.8065).
constexpr double kFt = 0.3048;                 // m per ft
constexpr double kLb = 0.45359237;             // kg per lb
constexpr double kLbf = 4.4482216152605;       // N per lbf
constexpr double kLbfFt = kLbf * kFt;          // N·m per lbf·ft
constexpr double kSlugFt2 = kLbf * kFt;        // kg·m² per slug·ft² (slug = lbf·s²/ft): 1.3558179483314004
constexpr double kPsf = kLbf / (kFt * kFt);    // Pa per lbf/ft²

/// F_B' → F_B for a roll σ of F_B about x relative to F_B' (as in six_dof.cpp), and dL/dσ.
Mat3 roll_BBp(double sigma) {
  const double c = std::cos(sigma), s = std::sin(sigma);
  Mat3 L;
  L << 1, 0, 0, 0, c, s, 0, -s, c;
  return L;
}
Mat3 droll_BBp(double sigma) {
  const double c = std::cos(sigma), s = std::sin(sigma);
  Mat3 L;
  L << 0, 0, 0, 0, -s, c, 0, -c, -s;
  return L;
}

}  // namespace

const char* unit_system_name(UnitSystem u) { return u == UnitSystem::Metric ? "metric" : "imperial"; }

std::string unit_label(Dimension d, UnitSystem u) {
  const bool m = u == UnitSystem::Metric;
  switch (d) {
    case Dimension::Time: return "(SEC)";
    case Dimension::Length: return m ? "(M)" : "(FT)";
    case Dimension::Speed: return m ? "(M/S)" : "(FT/S)";
    case Dimension::Acceleration: return m ? "(M/S2)" : "(FT/S2)";
    case Dimension::Angle: return "(DEG)";
    case Dimension::AngularRate: return "(DEG/S)";
    case Dimension::AngularAcceleration: return "(DEG/S2)";
    case Dimension::Pressure: return m ? "(N/M2)" : "(LB/FT2)";
    case Dimension::Mass: return m ? "(KG)" : "(LB)";
    case Dimension::Force: return m ? "(N)" : "(LB)";
    case Dimension::Moment: return m ? "(N*M)" : "(LB*FT)";
    case Dimension::Inertia: return m ? "(KG*M2)" : "(SL*FT2)";
    case Dimension::Dimensionless: return "(-)";
  }
  return "(?)";
}

double to_units(double si, Dimension d, UnitSystem u) {
  if (u == UnitSystem::Metric) return si;
  switch (d) {
    case Dimension::Length:
    case Dimension::Speed:
    case Dimension::Acceleration: return si / kFt;
    case Dimension::Pressure: return si / kPsf;
    case Dimension::Mass: return si / kLb;
    case Dimension::Force: return si / kLbf;
    case Dimension::Moment: return si / kLbfFt;
    case Dimension::Inertia: return si / kSlugFt2;
    default: return si;
  }
}

const std::vector<OutputTable>& output_tables() {
  using D = Dimension;
  static const std::vector<OutputTable> t = {
      {1, "TRAJECTORY AND ASPECT ANGLES",
       {{"TIME", D::Time, "time t"},
        {"RANGE", D::Length, "x_I of the cg (downrange, from the F_I origin; XI)"},
        {"CROSS-R", D::Length, "y_I of the cg (YI)"},
        {"ALT", D::Length, "height of the cg above the launch point, -z_I (-ZI)"},
        {"VELOC", D::Speed, "ground speed |v| (sqrt(U^2+V^2+W^2))"},
        {"ELEV", D::Angle, "flight-path elevation atan2(-zdot_I, sqrt(xdot_I^2+ydot_I^2))"},
        {"AZIM", D::Angle, "flight-path azimuth atan2(ydot_I, xdot_I)"},
        {"U-DOT", D::Acceleration, "du/dt of the body-axis ground velocity u (UD; clamped >= 0 on the rail)"},
        {"ASP-ELV", D::Angle, "aspect elevation of the vehicle seen by the observer (2.10)"},
        {"ASP-AZ", D::Angle, "aspect azimuth of the vehicle seen by the observer (2.10)"}}},
      {2, "ATTITUDE AND RATES",
       {{"TIME", D::Time, "time t"},
        {"THETA", D::Angle, "Euler elevation theta of F_B"},
        {"PSI", D::Angle, "Euler azimuth psi of F_B"},
        {"PHI", D::Angle, "Euler bank phi of F_B"},
        {"P", D::AngularRate, "body roll rate p (F_B)"},
        {"Q", D::AngularRate, "body pitch rate q (F_B)"},
        {"R", D::AngularRate, "body yaw rate r (F_B)"},
        {"P-DOT", D::AngularAcceleration, "dp/dt (F_B components)"},
        {"Q-DOT", D::AngularAcceleration, "dq/dt (F_B components)"},
        {"R-DOT", D::AngularAcceleration, "dr/dt (F_B components)"}}},
      {3, "AERODYNAMIC ANGLES, MASS, CG, CP, WIND (BODY AXES)",
       {{"TIME", D::Time, "time t"},
        {"ALPHA", D::Angle, "angle of attack atan2(w_air, u_air)"},
        {"BETA", D::Angle, "sideslip atan2(v_air, sqrt(u_air^2+w_air^2))"},
        {"DYN.PRESS", D::Pressure, "dynamic pressure q = rho V^2/2"},
        {"MACH", D::Dimensionless, "Mach number"},
        {"WGHT", D::Mass, "vehicle mass (the listing's weight WGHT; lb = pound mass)"},
        {"C.G", D::Length, "x of the cg in F_R (rearward from the nose)"},
        {"C.P", D::Length, "x of the centre of pressure in F_R (factors DXCP, TCCP applied)"},
        {"WIND-X", D::Speed, "wind, F_B x component (L_BI W_I)"},
        {"WIND-Y", D::Speed, "wind, F_B y component"},
        {"WIND-Z", D::Speed, "wind, F_B z component"}}},
      {4, "FORCES AND MOMENTS (BODY AXES, MOMENTS ABOUT THE CG)",
       {{"TIME", D::Time, "time t"},
        {"FX-AERO", D::Force, "aerodynamic force X (F_B)"},
        {"FY-AERO", D::Force, "aerodynamic force Y (F_B, pseudo fin included)"},
        {"FZ-AERO", D::Force, "aerodynamic force Z (F_B, pseudo fin included)"},
        {"FX-THR", D::Force, "thrust force X_T (F_B)"},
        {"FY-THR", D::Force, "thrust force Y_T (F_B)"},
        {"FZ-THR", D::Force, "thrust force Z_T (F_B)"},
        {"TX-AERO", D::Moment, "aerodynamic rolling moment L (damping and fin cant included)"},
        {"TY-AERO", D::Moment, "aerodynamic pitching moment M"},
        {"TZ-AERO", D::Moment, "aerodynamic yawing moment N"},
        {"TX-THR", D::Moment, "thrust rolling moment L_T"},
        {"TY-THR", D::Moment, "thrust pitching moment M_T"},
        {"TZ-THR", D::Moment, "thrust yawing moment N_T"}}},
      {5, "COUPLING AND DAMPING MOMENTS, WIND (F_I)",
       {{"TIME", D::Time, "time t"},
        {"COUP-L", D::Moment, "inertial coupling moment, x: -(w_frame x I w) (-HCA)"},
        {"COUP-M", D::Moment, "inertial coupling moment, y (-HCB)"},
        {"COUP-N", D::Moment, "inertial coupling moment, z (-HCC)"},
        {"DAMP-L", D::Moment, "inertia-rate (jet) damping moment, x: -(dI/dt w) (-HDA)"},
        {"DAMP-M", D::Moment, "inertia-rate damping moment, y (-HDB)"},
        {"DAMP-N", D::Moment, "inertia-rate damping moment, z (-HDC)"},
        {"WW1", D::Speed, "wind W1, F_I x component"},
        {"WW2", D::Speed, "wind W2, F_I y component"},
        {"WW3", D::Speed, "wind W3, F_I z component (down)"}}},
      {6, "MASS PROPERTIES",
       {{"TIME", D::Time, "time t"},
        {"WEIGHT", D::Mass, "vehicle mass (lb = pound mass)"},
        {"X-CG", D::Length, "cg x in F_R (rearward from the nose)"},
        {"Y-CG", D::Length, "cg y in F_R"},
        {"Z-CG", D::Length, "cg z in F_R"},
        {"I-XX", D::Inertia, "moment of inertia about the cg, F_B x"},
        {"I-YY", D::Inertia, "moment of inertia about the cg, F_B y"},
        {"I-ZZ", D::Inertia, "moment of inertia about the cg, F_B z"},
        {"I-XY", D::Inertia, "product of inertia sum(m x y), F_B about the cg (tensor entry = -I-XY)"},
        {"I-XZ", D::Inertia, "product of inertia sum(m x z)"},
        {"I-YZ", D::Inertia, "product of inertia sum(m y z)"}}},
  };
  return t;
}

std::vector<TablePoint> table_points(const SixDof& sys, const FlightResult& r) {
  if (r.row_state.size() != r.rows.size() || r.row_mode.size() != r.rows.size() ||
      r.row_event.size() != r.rows.size())
    throw std::invalid_argument("tables: the flight result has no recorded states for its rows");
  const StateLayout& S = sys.layout();
  const bool nonrolling = sys.vehicle().sim.formulation == Formulation::Nonrolling;
  std::vector<TablePoint> out;
  std::vector<double> ydot(S.size);
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const std::string& ev = r.row_event[k];
    if (!is_grid_row(ev)) continue;
    const double t = r.rows[k][0];
    // The last row repeats a sample when the flight ends on the grid (e.g. at the time limit).
    if (ev == "end" && !out.empty() && std::abs(out.back().fp.t - t) <= 1e-12 * std::max(1.0, std::abs(t))) continue;
    const std::vector<double>& y = r.row_state[k];
    TablePoint p;
    Branch b;  // as the trajectory rows: the value at t itself
    b.mode = r.row_mode[k];
    sys.evaluate(t, y, b, p.fp, ydot);
    p.udot = ydot[S.v_B];  // x is the same axis in F_B and F_B'
    const Vec3 wdot_F(ydot[S.w_B], ydot[S.w_B + 1], ydot[S.w_B + 2]);
    if (nonrolling && S.has_roll) {
      // ω_B = L_BF(σ) ω_F with σ̇ = p: ω̇_B = L_BF ω̇_F + (dL_BF/dσ) p ω_F.
      const double sigma = y[S.roll];
      const Vec3 w_F(y[S.w_B], y[S.w_B + 1], y[S.w_B + 2]);
      p.wdot_B = roll_BBp(sigma) * wdot_F + droll_BBp(sigma) * w_F * w_F.x();
    } else {
      p.wdot_B = wdot_F;
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<double> table_values(int table, const TablePoint& p, const Vehicle& v) {
  const FlightPoint& fp = p.fp;
  const auto& m = fp.mass;
  switch (table) {
    case 1: {
      std::vector<double> row;
      trajectory_row(fp, v, row);  // the aspect angles exactly as trajectory.csv has them
      static const std::size_t i_el = trajectory_column("aspect_elevation"), i_az = trajectory_column("aspect_azimuth");
      const Vec3& vi = fp.v_I;
      return {fp.t, fp.r_I.x(), fp.r_I.y(), fp.height_m, vi.norm(),
              std::atan2(-vi.z(), std::hypot(vi.x(), vi.y())) * kDeg, std::atan2(vi.y(), vi.x()) * kDeg,
              p.udot, row[i_el], row[i_az]};
    }
    case 2:
      return {fp.t, fp.euler.theta * kDeg, fp.euler.psi * kDeg, fp.euler.phi * kDeg,
              fp.w_B.x() * kDeg, fp.w_B.y() * kDeg, fp.w_B.z() * kDeg,
              p.wdot_B.x() * kDeg, p.wdot_B.y() * kDeg, p.wdot_B.z() * kDeg};
    case 3: {
      const Vec3 wind_B = fp.L_BI * fp.wind_I;
      return {fp.t, fp.aero.alpha * kDeg, fp.aero.beta * kDeg, fp.aero.qbar, fp.aero.mach, m.mass_kg,
              m.cg_R.x(), fp.aero.xcp_m, wind_B.x(), wind_B.y(), wind_B.z()};
    }
    case 4: {
      const Vec3 &Fa = fp.aero.force_B, &Ft = fp.thrust.force_B, &Ma = fp.aero.moment_B, &Mt = fp.thrust.moment_B;
      return {fp.t, Fa.x(), Fa.y(), Fa.z(), Ft.x(), Ft.y(), Ft.z(), Ma.x(), Ma.y(), Ma.z(), Mt.x(), Mt.y(), Mt.z()};
    }
    case 5: {
      // The terms of the rotational equations besides the applied moments, as the formulation
      // integrates them: I ω̇ = M − İ ω − ω_frame × (I ω); ω_frame = ω for F_B, (0, q, r) for F_B'.
      const bool nonrolling = v.sim.formulation == Formulation::Nonrolling;
      const Vec3 w_frame = nonrolling ? Vec3(0.0, fp.w_B.y(), fp.w_B.z()) : fp.w_B;
      const Vec3 coup = -w_frame.cross(m.inertia_B * fp.w_B);
      const Vec3 damp = -(m.inertia_dot_B * fp.w_B);
      return {fp.t, coup.x(), coup.y(), coup.z(), damp.x(), damp.y(), damp.z(),
              fp.wind_I.x(), fp.wind_I.y(), fp.wind_I.z()};
    }
    case 6: {
      const Mat3& I = m.inertia_B;
      return {fp.t, m.mass_kg, m.cg_R.x(), m.cg_R.y(), m.cg_R.z(), I(0, 0), I(1, 1), I(2, 2),
              -I(0, 1), -I(0, 2), -I(1, 2)};
    }
    default: throw std::out_of_range("tables: table " + std::to_string(table) + " (expected 1..6)");
  }
}

std::string tables_text(const SixDof& sys, const FlightResult& r, int n_tables, UnitSystem u,
                        const std::string& case_name) {
  if (n_tables < 1 || n_tables > kOutputTables)
    throw std::out_of_range("tables: " + std::to_string(n_tables) + " tables (expected 1..6)");
  const Vehicle& v = sys.vehicle();
  const std::vector<TablePoint> pts = table_points(sys, r);
  constexpr int kWidth = 13;
  std::string s;
  s += "balsim output tables (the 1983 BALSIM subroutine OUTPU, DRES SM 1081 A1.5; docs/output-tables.md)\n";
  s += fmt::format("vehicle: {}{}   source: {}\n", v.name, case_name.empty() ? "" : "   case: " + case_name, v.source);
  s += fmt::format("units: {}   (values with 6 significant digits; angles in degrees)\n",
                   u == UnitSystem::Metric ? "metric (SI)" : "imperial (ft, lb, lbf, slug*ft^2; LB is lbf in force columns)");
  s += fmt::format("rows: t = 0, every {:g} s (DELPT), and the last point: {} rows; event rows are not listed\n",
                   v.sim.sample_dt_s, pts.size());
  for (const OutputTable& t : output_tables()) {
    if (t.number > n_tables) break;
    s += fmt::format("\nTABLE {}  {}\n", t.number, t.title);
    for (const auto& c : t.columns) s += fmt::format("{:>{}}", c.name, kWidth);
    s += "\n";
    for (const auto& c : t.columns) s += fmt::format("{:>{}}", unit_label(c.dim, u), kWidth);
    s += "\n";
    for (const TablePoint& p : pts) {
      const std::vector<double> vals = table_values(t.number, p, v);
      for (std::size_t j = 0; j < vals.size(); ++j)
        s += fmt::format("{:>{}.6g}", to_units(vals[j], t.columns[j].dim, u) + 0.0, kWidth);  // + 0: no "-0"
      s += "\n";
    }
  }
  return s;
}

}  // namespace balsim
