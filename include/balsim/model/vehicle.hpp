// balsim — the immutable vehicle description (SI units, radians).
//
// Everything the 1983 BALSIM input deck (DRES SM 1081, Appendix 1, A1.2 items 1–80)
// can say, plus the options balsim adds, converted to SI at the edges (YAML loader,
// deck reader). A Vehicle is built once, validated by `validate()` and then only read:
// the right-hand side is a pure function of (t, y) and a `const Vehicle&`.
//
// Frames (SM 1081 §2.2, Fig. 1, 2, 4):
//   F_I  inertial, origin at the launch site on the ground, x downrange, z down.
//   F_B  body, origin at the centre of mass, x forward through the nose, z down.
//   F_R  structural, origin on the nose datum plane on the axis, x REARWARD, z down;
//        F_B is F_R rotated by π about y:  x_B = −x_R, y_B = y_R, z_B = −z_R
//        (about the cg).  Positions in F_R are given in cylindrical form
//        (x, r, φ):  y_R = r cos φ,  z_R = r sin φ   (listing statements after label 500).
#pragma once

#include "balsim/integrators/settings.hpp"

#include <optional>
#include <string>
#include <vector>

#include "balsim/legacy/listing_physics.hpp"

namespace balsim {

/// Equations-of-motion formulation (A1.2 item 1, NOROL).
enum class Formulation {
  General,       ///< NOROL = −1: F_B, full inertia tensor with products, (2.3,16–17)
  Axisymmetric,  ///< NOROL =  0: F_B, principal axes, (2.3,23)
  Nonrolling     ///< NOROL =  1: F_B', non-rolling frame, (2.3,28–31)
};

/// Attitude representation carried in the state vector.
enum class AttitudeRep {
  Quaternion,  ///< unit quaternion q_IB (default; no singularity at θ = ±90°)
  Euler        ///< the report's Euler-angle rates (2.3,20), singular at θ = ±90°
};

enum class AtmosphereModel {
  US1976,     ///< US Standard Atmosphere 1976, −5…1000 km geometric (default)
  Legacy1962  ///< the report's troposphere formulas (2.9,1–6), exactly as printed
};

enum class GravityModel {
  InverseSquare,  ///< g = g0 (rE/(rE+h))²  (2.9,5–6)
  Constant        ///< g = g0
};

/// A position in F_R, cylindrical coordinates (A1.2 items 35–37, 58–60, 63–66).
struct Cylindrical {
  double x_m = 0.0;     ///< along the F_R x-axis, rearward from the nose datum [m]
  double r_m = 0.0;     ///< radial distance from the F_R x-axis [m]
  double phi_rad = 0.0; ///< angle: y_R = r cos φ, z_R = r sin φ [rad]
};

/// A tabulated function y(x) with strictly increasing abscissae.
struct Table {
  std::vector<double> x;
  std::vector<double> y;
};

struct AtmosphereSpec {
  AtmosphereModel model = AtmosphereModel::US1976;
  /// Percentage deviations from standard (A1.2 items 76–79): altitude above sea
  /// level [m] → ΔT [%], Δp [%]; linear interpolation, held constant beyond the
  /// ends. Empty → standard atmosphere.
  std::vector<double> dev_alt_m, dev_temperature_pct, dev_pressure_pct;
  /// A deck with NALTA = 1: the listing's constant factors RHFCT (density) and VSFCT (speed
  /// of sound), computed by the deck converter with the listing's ATMOS at ALTO; used only with
  /// the listing switch nalta1_factors (the deviation rows above carry the same state for
  /// balsim's own physics). 0 = not a NALTA = 1 deck.
  double listing_density_factor = 0.0, listing_sound_factor = 0.0;
};

struct GravitySpec {
  GravityModel model = GravityModel::InverseSquare;
  double g0_mps2 = 9.80665;        ///< sea-level gravity [m/s²]
  double r_earth_m = 6356766.0;    ///< Earth radius to the sea-level datum [m]
};

/// The Earth under the flight (physics/earth.hpp, docs/earth.md).
enum class EarthModel {
  Flat,   ///< BALSIM's flat, non-rotating Earth (§2.2): F_I inertial, gravity along +z_I
  Wgs84   ///< the rotating WGS-84 ellipsoid: F_I is the launch site's NED frame, fixed to the Earth
};
/// Gravity on the WGS-84 Earth (the flat Earth uses GravitySpec).
enum class EarthGravity {
  Normal,  ///< the WGS-84 normal gravity field (GeographicLib::NormalGravity), centrifugal included
  J2       ///< point mass + J2 zonal term (GM, a of WGS-84, J2 from EarthSpec), plus centrifugal
};
struct EarthSpec {
  EarthModel model = EarthModel::Flat;
  EarthGravity gravity = EarthGravity::Normal;
  double j2 = 1.0826298213133061e-3;  ///< J2 for EarthGravity::J2 (default: the WGS-84 normal field's J2)
  double latitude_rad = 0.0;          ///< geodetic latitude of the launch site (F_I origin) [rad]
  double longitude_rad = 0.0;         ///< longitude of the launch site [rad]
};

/// Wind (§2.8): altitude above sea level [m] → (W1, W2, W3) in F_I [m/s]; linear
/// interpolation, held constant beyond the ends. Empty → still air.
struct WindSpec {
  std::vector<double> alt_m, w1_mps, w2_mps, w3_mps;
};

/// Direction of the drag force C_D q S (balsim addition; BALSIM has only Body).
enum class DragAxis {
  Body,     ///< along −x_B: X = −C_D q S (2.4,1a), an axial force (finned rockets)
  Airspeed  ///< opposite the airspeed: F = −C_D q S V_B/|V_B| (a sphere, a tumbling body)
};

/// Aerodynamics (§2.4, A1.2 items 8–12, 26–33). Coefficients per radian.
struct AeroSpec {
  double ref_diameter_m = 0.0;  ///< b [m]
  double ref_area_m2 = 0.0;     ///< S [m²]
  std::vector<double> mach;     ///< Mach numbers, strictly increasing
  std::vector<double> cd;       ///< C_D(M)
  std::vector<double> cn_alpha; ///< C_Nα(M), pitch-plane normal-force slope [1/rad]
  std::vector<double> cn_beta;  ///< C_Nβ(M), yaw-plane slope [1/rad]; empty → = cn_alpha
  std::vector<double> xcp_m;    ///< x_ac(M), centre of pressure, F_R x [m]
  DragAxis drag_axis = DragAxis::Body;  ///< direction of the C_D force
  double fxcd = 1.0;            ///< factor on C_D (FXCD)
  double fxcn = 1.0;            ///< factor on C_Nα (FXCN)
  double dxcp_m = 0.0;          ///< shift of x_ac, + rearward (DXCP) [m]
  double clp = 0.0;             ///< roll damping C_lp [1/rad], per (p b / 2V)
  double cmq = 0.0;             ///< pitch damping C_mq [1/rad], per (q b / 2V)
  double cnr = 0.0;             ///< yaw damping C_nr [1/rad]; = cmq unless given
  /// Reference lengths of the damping terms (the usual convention: C_lp and C_nr with the span,
  /// C_mq with the chord); empty → b. Each term is C · rate · ¼ ρ V S l² (aerodynamics.hpp).
  std::optional<double> clp_length_m, cmq_length_m, cnr_length_m;
  double clr = 0.0;             ///< cross term: roll moment due to yaw rate C_lr [1/rad], per (r l_p / 2V)
  double cnp = 0.0;             ///< cross term: yaw moment due to roll rate C_np [1/rad], per (p l_r / 2V)
  double cl_delta = 0.0;        ///< fin-cant roll forcing C_lδ [1/rad] (CLDA)
  double fin_cant_rad = 0.0;    ///< δ_fin [rad] (DELTF)
  // Pseudo fin (2.4,9–12): an aerodynamic asymmetry.
  double pf_cl_alpha = 0.0;     ///< C_Lα of the pseudo fin, relative to S [1/rad] (CLFIN)
  double pf_cant_rad = 0.0;     ///< (δ_fin)_pseudo [rad] (DDFIN)
  double pf_x_m = 0.0;          ///< x_ac,fin in F_R [m] (CPFIN)
  double pf_phi_rad = 0.0;      ///< φ_fin [rad] (PHFIN)
  double pf_efficiency = 0.0;   ///< e_fin (FIFAC)
};

/// Airframe, empty (A1.2 items 34–40). Inertias about the airframe's own cg, in F_B axes.
struct Airframe {
  double mass_kg = 0.0;
  Cylindrical cg;
  double ixx_kgm2 = 0.0, iyy_kgm2 = 0.0, izz_kgm2 = 0.0;
};

/// Payload point mass (A1.2 items 41–44).
struct Payload {
  double mass_kg = 0.0;
  Cylindrical cg;
};

/// A motor type (A1.2 items 46–53).
struct MotorType {
  std::string name;
  double case_mass_kg = 0.0;        ///< motor less propellant (WTE)
  double propellant_mass_kg = 0.0;  ///< loaded propellant (WTPR)
  double isp_s = 0.0;               ///< specific impulse (SPIMP) [s]
  double thrust_factor = 1.0;       ///< CTHR: thrust = CTHR · table
  double time_factor = 1.0;         ///< CTHRT: table time scaled by CTHRT
  Table thrust;                     ///< table time [s] → thrust [N], starts at t = 0
};

/// A stage (A1.2 items 55–70): 1–3 motors of one type fired together.
struct Stage {
  std::string name;
  int motor_type = 0;          ///< index into Vehicle::motor_types
  int motor_count = 1;         ///< 1..3 (A1.2 item 58: 2nd mirrored, 3rd on the axis)
  double ignition_time_s = 0;  ///< TIG
  Cylindrical thrust_point;    ///< key motor's point of action (XTHR, RTHR, PTHR); φ_TH = PTHR
  double thrust_theta_rad = 0; ///< θ_TH (DTHR), Appendix 2
  double thrust_delta_rad = 0; ///< δ_TH (ATHR), Appendix 2
  Cylindrical case_cg;         ///< key motor's empty-case cg (XEMPT, REMPT, PEMPT)
  Cylindrical propellant_cg;   ///< key motor's propellant cg (XPROP, RPROP, PPROP)
  double nozzle_torque_m = 0;  ///< TORQL: nozzle roll torque per unit thrust [N·m/N]
  double plume_drag = 1.0;     ///< TCCD: factor on C_D while burning
  double plume_normal = 1.0;   ///< TCCL: factor on C_Nα while burning
  double plume_cp = 1.0;       ///< TCCP: factor on x_ac while burning
  bool failed = false;         ///< stage failure: never ignites
  /// Early burnout (the stage key burn_fraction; a dispersion failure mode sets it per sample):
  /// the motor's thrust table cut at table time f·τ_last (physics/propulsion.hpp,
  /// cut_thrust_table); 1 = full burn.
  double burn_fraction = 1.0;
};

/// Launcher and initial conditions (§2.7, A1.2 items 3–7).
struct LaunchSpec {
  double rail_length_m = 0.0;  ///< s_G; 0 → free flight from t = 0
  double x0_m = 0.0, y0_m = 0.0;  ///< x_I(0), y_I(0) [m]
  double altitude_m = 0.0;     ///< h_ASL(0) of the cg at rest on the launcher [m]
  double u0_mps = 0.0, v0_mps = 0.0, w0_mps = 0.0;  ///< ground velocity in F_B [m/s]
  double theta0_rad = 0.0, psi0_rad = 0.0, phi0_rad = 0.0;  ///< Euler angles (Etkin)
  double p0_radps = 0.0, q0_radps = 0.0, r0_radps = 0.0;    ///< body rates [rad/s]
};

/// Observer for aspect angles (§2.10). Position in F_I; heading ψ_T about z_I.
struct ObserverSpec {
  double x_m = 18500.0, y_m = 0.0, z_m = 0.0;  ///< the listing's observer: 18,500 m downrange
  double psi_rad = 0.0;
};

/// Simulation controls (A1.2 item 2) that belong to the vehicle file.
struct SimulationSpec {
  Formulation formulation = Formulation::General;
  AttitudeRep attitude = AttitudeRep::Quaternion;
  double t_stop_s = 300.0;        ///< TSTOP
  double alt_stop_m = 0.0;        ///< ALTST: end when descending through this height above launch
  double sample_dt_s = 0.1;       ///< output interval (DELPT)
  double dt_coast_s = 0.01;       ///< DEL1, rk4 step while no motor burns
  double dt_burn_s = 0.002;       ///< DEL2, rk4 step while any motor burns
  /// `simulation.rtol` / `simulation.atol` (cvode, erk): unset → the integrator's default
  /// (or the command line's); atol per state group (docs/integrators.md, "Tolerances").
  std::optional<double> rtol;
  std::optional<AbsTolGroups> atol;
};

struct Vehicle {
  std::string name;
  std::string source;  ///< file it came from (for messages)
  SimulationSpec sim;
  LaunchSpec launch;
  AtmosphereSpec atmosphere;
  GravitySpec gravity;
  EarthSpec earth;
  WindSpec wind;
  AeroSpec aero;
  Airframe airframe;
  Payload payload;
  std::vector<MotorType> motor_types;
  std::vector<Stage> stages;
  ObserverSpec observer;
  /// The 1983 listing's physics switches (`physics: listing1983`, legacy/listing1983.hpp);
  /// all off: balsim's physics.
  ListingPhysics listing;
};

/// Standard gravity used in the definition of specific impulse (ṁ = T/(Isp g0)).
inline constexpr double kIspG0 = 9.80665;

/// Checks every invariant the physics relies on; throws balsim::InputError naming the
/// offending key path. Loaders call it after filling the struct.
void validate(const Vehicle& v);

}  // namespace balsim
