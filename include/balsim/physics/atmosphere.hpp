// balsim — atmosphere model (DRES SM 1081 §2.9, equations (2.9,1–5); A1.2 items 76–79).
//
// Input: geometric altitude above sea level h_ASL [m]. Output: temperature [K],
// pressure [Pa], density [kg/m³], speed of sound [m/s]. No frames involved.
//
// Models (AtmosphereSpec::model):
//   US1976 (default) — U.S. Standard Atmosphere 1976, valid for −5 000 m ≤ h ≤ 1 000 000 m
//     geometric (outside: OutOfModelRange, a std::domain_error): the lower seven layers below,
//     for −5 000 m ≤ h ≤ 86 000 m, and above 86 000 m the standard's upper model (temperature
//     segments and number densities of N2, O, O2, Ar, He, H; us1976_upper.hpp), with
//       T the kinetic temperature, p = Σn·k·T, ρ = Σn·M/N_A,  a = √(γ·p/ρ)  (γ = 1.4).
//     The standard defines no speed of sound above 86 km (the continuum assumption fails as
//     the mean free path grows); √(γ·p/ρ) = √(γ·R*·T/M) continues the lower layers' formula
//     with the local mean molar mass M and is continuous at 86 km. It only scales the Mach
//     number of the aerodynamic tables, where q̄ is negligible. Steps at 86 km (the upper
//     model's value over the lower's, − 1): T −4.2e-4 (the lower layers return T_M, the upper
//     model the kinetic T), p +1.1e-5, ρ +8.1e-6, a +1.4e-6 (the standard's boundary number
//     densities, rounded to 7 figures, against the lower layers' p and ρ).
//       H = r0·h/(r0 + h)                                  geopotential altitude [m']
//       T = T_b + L_b·(H − H_b)                            (layer b: H_b ≤ H < H_b+1)
//       p = p_b·(T_b/T)^(g0'·M0/(R*·L_b))                 L_b ≠ 0
//       p = p_b·exp(−g0'·M0·(H − H_b)/(R*·T_b))           L_b = 0
//       ρ = p·M0/(R*·T),   a = √(γ·R*·T/M0)
//     with r0 = 6 356 766 m, g0' = 9.80665, R* = 8314.32 J/(kmol·K), M0 = 28.9644
//     kg/kmol, γ = 1.4, T0 = 288.15 K, p0 = 101 325 Pa. The base pressures p_b are
//     derived from these equations at construction of the layer table (not rounded
//     published values). Above 80 km the returned temperature is the molecular-scale
//     temperature T_M; the standard's kinetic temperature there is T_M·(M/M0), lower by
//     at most 0.042 % at 86 km. p, ρ and a are the standard's exactly (they depend on
//     T_M only).
//   Legacy1962 — the report's troposphere formulas exactly as printed:
//       R = rE/(h + rE),  rE = 6.3567658e6 m                              (2.9,5)
//       T = 288.15 − 0.0065·h·R                                           (2.9,1)
//       p = 101300·(T/288.15)^5.255                                       (2.9,2)
//       a = 20.0463·√T                                                    (2.9,3)
//       ρ = 0.00348454·p/T                                                (2.9,4)
//     The report states validity for h ≤ 11 100 m (troposphere); like the report and
//     the listing, balsim keeps the same formulas above that. T reaches 0 K at
//     h ≈ 44 642 m (max_altitude_m()); at or above it, and below −5 000 m,
//     at()/standard() throw OutOfModelRange (a std::domain_error).
//
// Deviations (A1.2 items 76–79): tables altitude ASL [m] → ΔT [%], Δp [%], linearly
// interpolated, held constant beyond the ends (a single row: constant everywhere):
//   T' = T·(1 + ΔT/100),  p' = p·(1 + Δp/100),
//   ρ and a recomputed from T' and p' with the model's own formulas above.
// NOTE: the 1983 listing (subroutine ATMOS, `PN = PN*(1.+DT/100.)`) scales the pressure
// by the TEMPERATURE deviation and ignores the pressure column — a coding error. balsim
// implements the behaviour the report states (pressure scaled by Δp).
//
// Everything here is immutable after construction; all queries are pure const functions.
#pragma once

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/table.hpp"

#include <array>

#include <vector>

namespace balsim {

/// Altitude derivatives d/dh (geometric h) of the deviated state — exact derivatives of the
/// formulas below: dH/dh = (r0/(r0 + h))², dT/dH = L_b, dp/dH = −g0'·M0·p/(R*·T) (both US 1976
/// branches), Legacy1962 dT/dh = −0.0065·R², dp/dh = 5.255·p·(dT/dh)/T; deviations by the
/// product rule with the slope of the deviation table; dρ/dh = ρ·(p'_h/p' − T'_h/T'),
/// da/dh = a·T'_h/(2T'). Where the profile has a kink (a layer base, a deviation-table row) the
/// derivative of the piece above is returned.
struct AtmosphereGradient {
  double temperature_Kpm;        ///< dT'/dh [K/m]
  double pressure_Papm;          ///< dp'/dh [Pa/m]
  double density_kgpm3_per_m;    ///< dρ/dh [kg/m⁴]
  double sound_speed_mps_per_m;  ///< da/dh [1/s]
};

struct AtmosphereState {
  double temperature_K;    ///< T' [K]
  double pressure_Pa;      ///< p' [Pa]
  double density_kgpm3;    ///< ρ [kg/m³]
  double sound_speed_mps;  ///< a [m/s]
};

/// Constants of the U.S. Standard Atmosphere 1976 (its Tables 2–4).
namespace us1976 {
inline constexpr double kR0_m = 6356766.0;        ///< effective Earth radius r0 [m]
inline constexpr double kG0 = 9.80665;            ///< g0' [m²/(s²·m')]
inline constexpr double kRstar = 8314.32;         ///< R* [J/(kmol·K)]
inline constexpr double kM0 = 28.9644;            ///< sea-level mean molar mass [kg/kmol]
inline constexpr double kGamma = 1.4;             ///< ratio of specific heats
inline constexpr double kT0_K = 288.15;           ///< sea-level temperature [K]
inline constexpr double kP0_Pa = 101325.0;        ///< sea-level pressure [Pa]
inline constexpr double kMinAltitude_m = -5000.0; ///< lowest geometric altitude of the tables
inline constexpr double kLayersTop_m = 86000.0;   ///< top of the seven-layer model (geometric)
inline constexpr double kMaxAltitude_m = 1000000.0; ///< top of the standard (us1976_upper.hpp)

/// Geopotential altitude H = r0·h/(r0 + h) [m'] of a geometric altitude h [m].
double geopotential_m(double h_geometric_m) noexcept;
}  // namespace us1976

/// Constants of the report's formulas (2.9,1–5), exactly as printed.
namespace legacy1962 {
inline constexpr double kRE_m = 6.3567658e6;  ///< r_E, Earth radius to the sea-level datum [m]
inline constexpr double kT0_K = 288.15;
inline constexpr double kLapse_Kpm = 0.0065;
inline constexpr double kP0_Pa = 101300.0;
inline constexpr double kExponent = 5.255;
inline constexpr double kSound = 20.0463;     ///< a = kSound·√T
inline constexpr double kDensity = 0.00348454;  ///< ρ = kDensity·p/T
inline constexpr double kMinAltitude_m = -5000.0;
}  // namespace legacy1962

class Atmosphere {
 public:
  /// Validates the deviation tables (equal lengths, strictly increasing finite altitudes,
  /// finite percentages > −100); throws InputError naming the offending field.
  /// `listing`: the 1983 ATMOS switches (legacy/listing_physics.hpp): imperial_atmosphere (the
  /// Legacy1962 formulas with RE = 20855531 ft, ρ = 6.75976e-6·p/T slug/ft³, a = 65.7688·√T
  /// ft/s, exactly converted), pressure_by_temperature_deviation, table_extrapolation.
  explicit Atmosphere(const AtmosphereSpec& spec, const ListingPhysics& listing = {});
  /// The same model rebuilt in place (SixDof::assign): the deviation tables' storage is
  /// reused, so tables no longer than those they replace allocate nothing. Throws as the constructor.
  void assign(const AtmosphereSpec& spec, const ListingPhysics& listing = {});

  /// State at geometric altitude h_asl_m [m], with the deviations applied.
  /// Throws OutOfModelRange (a std::domain_error) outside [min_altitude_m(), max_altitude_m()] (see header).
  AtmosphereState at(double h_asl_m) const;

  /// State of the undeviated model at h_asl_m [m]. Same domain as at().
  AtmosphereState standard(double h_asl_m) const;
  /// d/dh of at(h_asl_m) (see AtmosphereGradient). Same domain as at().
  AtmosphereGradient gradient(double h_asl_m) const;

  /// Upper end of the valid range [m]: 1 000 000 (US1976, inclusive) or the altitude where
  /// (2.9,1) gives T = 0 (Legacy1962, exclusive: ≈ 44 642 m).
  double max_altitude_m() const;
  /// Lower end of the valid range [m] (−5 000 m, inclusive, for both models).
  double min_altitude_m() const;
  /// The altitudes [m] between which a flight may go: [min_altitude_m(), flight_ceiling_m()].
  /// US1976: 1 000 000 m = max_altitude_m(). Legacy1962: where (2.9,1) gives T = 1 K (≈ 44 486 m;
  /// T = 0 K, max_altitude_m(), is 156 m higher), so that a and ρ stay finite at the ceiling.
  /// The flight's terminal state event "model_range" fires at these altitudes
  /// (docs/models/flight-limits.md), and the rhs evaluates the atmosphere at the altitude
  /// clamped to this range (clamp_to_flight_range), so that an integrator's trial stage
  /// beyond it is defined: identical inside the range, and no reported state lies outside.
  double flight_ceiling_m() const;
  /// h clamped to [min_altitude_m(), flight_ceiling_m()]: exactly h inside; NaN stays NaN.
  double clamp_to_flight_range(double h) const {
    return h < min_altitude_m() ? min_altitude_m() : h > flight_ceiling_m() ? flight_ceiling_m() : h;
  }

  AtmosphereModel model() const { return model_; }
  bool has_deviations() const { return !dev_alt_m_.empty(); }

 private:
  AtmosphereState from_tp(double T_K, double p_Pa) const;
  /// US1976 above 86 km: the state (deviated if `deviate`), and with `grad` its d/dh.
  AtmosphereState upper(double h, AtmosphereGradient* grad, bool deviate = true) const;
  /// The deviation factors 1 + ΔT/100, 1 + Δp/100 at h and their slopes d/dh.
  void deviation_factors(double h, double& fT, double& fp, double& dfT, double& dfp) const;
  std::array<double, 2> tp(double h, std::array<double, 2>* slope = nullptr) const;
  double dev_t(double h) const;
  double dev_p(double h) const;

  AtmosphereModel model_ = AtmosphereModel::US1976;
  double re_m_ = 0.0, density_ = 0.0, sound_ = 0.0, zero_t_m_ = 0.0;  ///< Legacy1962 constants (the report's or the listing's)
  bool p_by_t_ = false;
  Extrapolation ex_ = Extrapolation::Clamp;
  std::vector<double> dev_alt_m_, dev_t_pct_, dev_p_pct_;
  /// Listing switch nalta1_factors with a NALTA = 1 deck: RHO = RHO*RHFCT, VS = VS*VSFCT on the
  /// undeviated state (ATMOS, seed ~2330); the deviation rows are not used.
  bool factors_ = false;
  double rho_factor_ = 1.0, a_factor_ = 1.0;
};

}  // namespace balsim
