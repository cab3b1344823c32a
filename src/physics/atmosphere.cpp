// balsim — atmosphere models: US Standard Atmosphere 1976 (−5…1000 km; above 86 km
// physics/us1976_upper.cpp) and the report's
// troposphere formulas (2.9,1–5), with the percentage deviations of A1.2 items 76–79.
// See include/balsim/physics/atmosphere.hpp for the equations.
#include "balsim/physics/atmosphere.hpp"

#include "balsim/error.hpp"
#include "balsim/physics/table.hpp"
#include "balsim/physics/us1976_upper.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace balsim {

namespace {

// ---------------------------------------------------------------- US 1976 ---------

struct Layer {
  double H_m;      // base geopotential altitude H_b [m']
  double L_Kpm;    // lapse rate L_b [K/m']
  double T_K;      // base (molecular-scale) temperature T_b [K]
  double p_Pa;     // base pressure p_b [Pa]
  double expo;     // g0'·M0/(R*·L_b) (L_b ≠ 0): the same quotient as computed per call before
};

constexpr int kLayers = 7;
// US 1976 Table 4: base geopotential altitudes [km'] and lapse rates [K/km'].
constexpr std::array<double, kLayers> kBaseH_m{0.0,     11000.0, 20000.0, 32000.0,
                                               47000.0, 51000.0, 71000.0};
constexpr std::array<double, kLayers> kLapse_Kpm{-0.0065, 0.0,     0.0010, 0.0028,
                                                 0.0,     -0.0028, -0.0020};

// g0'·M0/R* [K/m'], the hydrostatic constant of the 1976 pressure equations (33a, 33b).
constexpr double kGMR = us1976::kG0 * us1976::kM0 / us1976::kRstar;

/// Pressure at geopotential H inside a layer, from the layer's base values (33a, 33b).
/// The layer table is built with pow; every flight point (flight = true) writes (T_b/T)^e as
/// exp(e·ln(T_b/T)): a log and an exp cost about 110 instructions against pow's 136 (glibc
/// 2.36, callgrind). Round-off: with z = e·ln x, the log's and the product's rounding give
/// |Δz| ≤ |z|·(1 + 1.04)·2⁻⁵³, which exp turns into a relative error |Δz| of the result, plus
/// exp's and pow's own (≤ 1 ulp each). Inside the seven layers |z| = |ln(p/p_b)| ≤ 2.83
/// (layer 5, 51 → 71 km'; 0.56 at −5 km), so the two forms differ by ≤ (2.83·2.04 + 2)·2⁻⁵³
/// < 9e-16 relative (about 4 ulp); tests/test_rhs_kernels.cpp checks it over the whole range.
/// Legacy1962's (2.9,2) keeps pow (its |z| reaches 30 near the T = 0 ceiling).
double layer_pressure(const Layer& b, double H_m, bool flight = false) {
  const double dH = H_m - b.H_m;
  if (b.L_Kpm == 0.0) return b.p_Pa * std::exp(-kGMR * dH / b.T_K);
  const double T = b.T_K + b.L_Kpm * dH;
  return b.p_Pa * (flight ? std::exp(b.expo * std::log(b.T_K / T)) : std::pow(b.T_K / T, b.expo));
}

/// The layer constants of base H_m with lapse rate L and base values T, p.
Layer make_layer(double H_m, double L, double T, double p) {
  return Layer{H_m, L, T, p, L == 0.0 ? 0.0 : kGMR / L};
}

/// The layer table: base temperatures and pressures derived layer by layer from
/// T0, p0 and the lapse rates (continuity of T and p at every base).
std::array<Layer, kLayers> make_layers() {
  std::array<Layer, kLayers> t{};
  t[0] = make_layer(kBaseH_m[0], kLapse_Kpm[0], us1976::kT0_K, us1976::kP0_Pa);
  for (int i = 1; i < kLayers; ++i) {
    const Layer& b = t[i - 1];
    const double H = kBaseH_m[i];
    t[i] = make_layer(H, kLapse_Kpm[i], b.T_K + b.L_Kpm * (H - b.H_m), layer_pressure(b, H));
  }
  return t;
}

const std::array<Layer, kLayers>& layers() {
  static const std::array<Layer, kLayers> table = make_layers();  // immutable, built once
  return table;
}

void check_us1976_range(double h) {
  if (!(h >= us1976::kMinAltitude_m && h <= us1976::kMaxAltitude_m))
    throw OutOfModelRange("US1976 atmosphere: geometric altitude " + message_number(h, 10) +
                            " m is outside the model's range [-5000, 1000000] m");
}

/// Standard (T_M, p) of the seven layers at geometric altitude h ≤ 86 km; with `slope`, also their d/dh there (dH/dh =
/// (r0/(r0 + h))², dT/dH = L_b, the hydrostatic dp/dH = −g0'·M0·p/(R*·T) in every layer).
std::array<double, 2> us1976_tp(double h, std::array<double, 2>* slope = nullptr) {
  check_us1976_range(h);
  const double H = us1976::geopotential_m(h);
  const auto& t = layers();
  int i = kLayers - 1;
  while (i > 0 && H < t[i].H_m) --i;  // H < 0 (down to −5 km) extends layer 0; at a base: the layer above
  const Layer& b = t[i];
  const std::array<double, 2> tp{b.T_K + b.L_Kpm * (H - b.H_m), layer_pressure(b, H, /*flight=*/true)};
  if (slope != nullptr) {
    const double r = us1976::kR0_m / (us1976::kR0_m + h);
    const double dHdh = r * r;
    *slope = {b.L_Kpm * dHdh, -kGMR * tp[1] / tp[0] * dHdh};
  }
  return tp;
}

// ------------------------------------------------------------- Legacy 1962 --------

/// h·R at which (2.9,1) gives T = 0.
constexpr double kLegacyZeroTHR_m = legacy1962::kT0_K / legacy1962::kLapse_Kpm;
/// Geometric altitude at which (2.9,1) gives T = 0: solve h·rE/(h + rE) = T0/L for h.
constexpr double legacy_zero_t_m(double re_m) {
  return kLegacyZeroTHR_m * re_m / (re_m - kLegacyZeroTHR_m);
}

// The listing's ATMOS constants (seed 2318–2332), exactly converted: RE = 20855531 ft,
// RHO = 6.75976E-6·PN/TK slug/ft³ (PN in Pa), VS = 65.7688·√TK ft/s.
constexpr double kListingRE_m = 20855531.0 * 0.3048;
constexpr double kSlugPerFt3 = 14.593902937206 / (0.3048 * 0.3048 * 0.3048);  // slug/ft³ → kg/m³
constexpr double kListingDensity = 6.75976e-6 * kSlugPerFt3;
constexpr double kListingSound = 65.7688 * 0.3048;

/// (T, p) of (2.9,1–2) at h with Earth radius re_m; with `slope`, also their d/dh (dT/dh =
/// −0.0065·R², as d(h·R)/dh = R²; dp/dh = 5.255·p·(dT/dh)/T).
std::array<double, 2> legacy_tp(double h, std::array<double, 2>* slope, double re_m, double zero_t_m) {
  if (!(h >= legacy1962::kMinAltitude_m))
    throw OutOfModelRange("Legacy1962 atmosphere: altitude " + message_number(h, 6) +
                            " m is below the valid range (>= -5000 m)");
  const double R = re_m / (h + re_m);                                      // (2.9,5)
  const double T = legacy1962::kT0_K - legacy1962::kLapse_Kpm * h * R;     // (2.9,1)
  if (!(T > 0.0) || h >= zero_t_m)
    throw OutOfModelRange("Legacy1962 atmosphere: at altitude " + message_number(h, 6) +
                            " m the troposphere formula (2.9,1) gives T = " + message_number(T, 6) +
                            " K; the model needs T > 0, i.e. h < " + message_number(zero_t_m, 6) +
                            " m");
  const double p = legacy1962::kP0_Pa * std::pow(T / legacy1962::kT0_K,
                                                 legacy1962::kExponent);   // (2.9,2)
  if (slope != nullptr) {
    const double dT = -legacy1962::kLapse_Kpm * R * R;
    *slope = {dT, legacy1962::kExponent * p / T * dT};
  }
  return {T, p};
}

void check_deviations(const AtmosphereSpec& s) {
  const std::size_t n = s.dev_alt_m.size();
  if (s.dev_temperature_pct.size() != n || s.dev_pressure_pct.size() != n)
    throw InputError("environment.atmosphere_deviations",
                     "altitude, temperature and pressure deviation tables differ in length (" +
                         std::to_string(n) + ", " + std::to_string(s.dev_temperature_pct.size()) +
                         ", " + std::to_string(s.dev_pressure_pct.size()) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = [i] { return indexed_key("environment.atmosphere_deviations", i); };  // only to throw
    if (!std::isfinite(s.dev_alt_m[i]))
      throw InputError(row(),
                       "altitude is not a finite number");
    if (i > 0 && !(s.dev_alt_m[i] > s.dev_alt_m[i - 1]))
      throw InputError(row(),
                       "altitudes must be strictly increasing (got " + message_number(s.dev_alt_m[i], 6) +
                           " after " + message_number(s.dev_alt_m[i - 1], 6) + ")");
    if (!std::isfinite(s.dev_temperature_pct[i]) || !(s.dev_temperature_pct[i] > -100.0))
      throw InputError(row(),
                       "dT_pct must be a finite percentage > -100 (got " +
                           message_number(s.dev_temperature_pct[i], 6) + ")");
    if (!std::isfinite(s.dev_pressure_pct[i]) || !(s.dev_pressure_pct[i] > -100.0))
      throw InputError(row(),
                       "dp_pct must be a finite percentage > -100 (got " +
                           message_number(s.dev_pressure_pct[i], 6) + ")");
  }
}

}  // namespace

double us1976::geopotential_m(double h_geometric_m) noexcept {
  return kR0_m * h_geometric_m / (kR0_m + h_geometric_m);
}

Atmosphere::Atmosphere(const AtmosphereSpec& spec, const ListingPhysics& listing) { assign(spec, listing); }

void Atmosphere::assign(const AtmosphereSpec& spec, const ListingPhysics& listing) {
  model_ = spec.model;
  re_m_ = listing.imperial_atmosphere ? kListingRE_m : legacy1962::kRE_m;
  density_ = listing.imperial_atmosphere ? kListingDensity : legacy1962::kDensity;
  sound_ = listing.imperial_atmosphere ? kListingSound : legacy1962::kSound;
  zero_t_m_ = legacy_zero_t_m(re_m_);
  p_by_t_ = listing.pressure_by_temperature_deviation;
  ex_ = listing.table_extrapolation ? Extrapolation::Linear : Extrapolation::Clamp;
  dev_alt_m_ = spec.dev_alt_m;  // copy-assignment: the vectors' storage is reused
  dev_t_pct_ = spec.dev_temperature_pct;
  dev_p_pct_ = spec.dev_pressure_pct;
  factors_ = false;
  rho_factor_ = a_factor_ = 1.0;
  if (model_ != AtmosphereModel::US1976 && model_ != AtmosphereModel::Legacy1962)
    throw InputError("environment.atmosphere", "unknown atmosphere model");
  check_deviations(spec);
  if (listing.nalta1_factors && spec.listing_density_factor > 0.0) {
    factors_ = true;
    rho_factor_ = spec.listing_density_factor;
    a_factor_ = spec.listing_sound_factor;
  }
}

AtmosphereState Atmosphere::from_tp(double T, double p) const {
  if (model_ == AtmosphereModel::US1976)
    return {T, p, p * us1976::kM0 / (us1976::kRstar * T),
            std::sqrt(us1976::kGamma * us1976::kRstar / us1976::kM0 * T)};
  return {T, p, density_ * p / T,                                          // (2.9,4)
          sound_ * std::sqrt(T)};                                          // (2.9,3)
}

std::array<double, 2> Atmosphere::tp(double h, std::array<double, 2>* slope) const {
  return model_ == AtmosphereModel::US1976 ? us1976_tp(h, slope) : legacy_tp(h, slope, re_m_, zero_t_m_);
}

double Atmosphere::dev_t(double h) const { return interpolate(dev_alt_m_, dev_t_pct_, h, ex_); }

double Atmosphere::dev_p(double h) const {
  // The listing's ATMOS: PN = PN*(1.+DT/100.) — the temperature column (seed 2325).
  return interpolate(dev_alt_m_, p_by_t_ ? dev_t_pct_ : dev_p_pct_, h, ex_);
}

void Atmosphere::deviation_factors(double h, double& fT, double& fp, double& dfT, double& dfp) const {
  fT = 1.0, fp = 1.0, dfT = 0.0, dfp = 0.0;
  if (dev_alt_m_.empty() || factors_) return;  // NALTA = 1 (listing): constant factors instead
  fT = 1.0 + dev_t(h) / 100.0;
  fp = 1.0 + dev_p(h) / 100.0;
  if (h < dev_alt_m_.back() || ex_ == Extrapolation::Linear) {  // Clamp: slope 0 from the last row up
    const auto& pc = p_by_t_ ? dev_t_pct_ : dev_p_pct_;
    dfT = interpolate_slope(dev_alt_m_, dev_t_pct_, h, ex_) / 100.0;
    dfp = interpolate_slope(dev_alt_m_, pc, h, ex_) / 100.0;
  }
}

AtmosphereState Atmosphere::upper(double h, AtmosphereGradient* grad, bool deviate) const {
  if (!(h <= us1976::kMaxAltitude_m)) check_us1976_range(h);  // throws
  const us1976::UpperPoint u = us1976::UpperAtmosphere::table().at(h);
  double fT = 1.0, fp = 1.0, dfT = 0.0, dfp = 0.0;
  if (deviate) deviation_factors(h, fT, fp, dfT, dfp);
  // T' = T·fT, p' = p·fp; ρ' = p'·M/(R*·T') with the local mean molar mass M: ρ·fp/fT.
  AtmosphereState st{u.temperature_K * fT, u.pressure_Pa * fp, u.density_kgpm3 * fp / fT, 0.0};
  st.sound_speed_mps = std::sqrt(us1976::kGamma * st.pressure_Pa / st.density_kgpm3);
  if (grad != nullptr) {
    grad->temperature_Kpm = u.dT_dz * fT + u.temperature_K * dfT;
    grad->pressure_Papm = u.pressure_Pa * (u.dlnp_dz * fp + dfp);
    const double dlnrho = u.dlnrho_dz + dfp / fp - dfT / fT;
    grad->density_kgpm3_per_m = st.density_kgpm3 * dlnrho;
    grad->sound_speed_mps_per_m = 0.5 * st.sound_speed_mps * (grad->pressure_Papm / st.pressure_Pa - dlnrho);
  }
  return st;
}

AtmosphereState Atmosphere::standard(double h) const {
  if (model_ == AtmosphereModel::US1976 && h > us1976::kLayersTop_m)
    return upper(h, nullptr, /*deviate=*/false);
  const auto s = tp(h);
  return from_tp(s[0], s[1]);
}

AtmosphereGradient Atmosphere::gradient(double h) const {
  if (model_ == AtmosphereModel::US1976 && h > us1976::kLayersTop_m) {
    AtmosphereGradient g;
    upper(h, &g);
    return g;
  }
  std::array<double, 2> d;
  const auto s = tp(h, &d);
  const double T = s[0], p = s[1];
  double fT, fp, dfT, dfp;
  deviation_factors(h, fT, fp, dfT, dfp);
  const AtmosphereState st = from_tp(T * fT, p * fp);
  AtmosphereGradient g;
  g.temperature_Kpm = d[0] * fT + T * dfT;
  g.pressure_Papm = d[1] * fp + p * dfp;
  g.density_kgpm3_per_m =
      st.density_kgpm3 * (g.pressure_Papm / st.pressure_Pa - g.temperature_Kpm / st.temperature_K);
  g.sound_speed_mps_per_m = 0.5 * st.sound_speed_mps * g.temperature_Kpm / st.temperature_K;
  if (factors_) {  // constant factors: the gradients scale with them
    g.density_kgpm3_per_m *= rho_factor_;
    g.sound_speed_mps_per_m *= a_factor_;
  }
  return g;
}

AtmosphereState Atmosphere::at(double h) const {
  if (model_ == AtmosphereModel::US1976 && h > us1976::kLayersTop_m) return upper(h, nullptr);
  const auto s = tp(h);
  if (factors_) {  // NALTA = 1 in the listing: IF(N.LE.1) GOTO 3, then RHO*RHFCT, VS*VSFCT
    AtmosphereState st = from_tp(s[0], s[1]);
    st.density_kgpm3 *= rho_factor_;
    st.sound_speed_mps *= a_factor_;
    return st;
  }
  if (dev_alt_m_.empty()) return from_tp(s[0], s[1]);
  // A1.2 items 76–79: percentage deviations, linear in altitude, held beyond the ends.
  // The 1983 ATMOS scales p by the temperature deviation (a coding error); here p is
  // scaled by the pressure deviation, as the report states (A1.2 item 79), unless the
  // listing's switch says otherwise (dev_p).
  const double dT = dev_t(h);
  const double dp = dev_p(h);
  return from_tp(s[0] * (1.0 + dT / 100.0), s[1] * (1.0 + dp / 100.0));
}

double Atmosphere::max_altitude_m() const {
  if (model_ == AtmosphereModel::US1976) return us1976::kMaxAltitude_m;
  return zero_t_m_;
}

double Atmosphere::flight_ceiling_m() const {
  if (model_ == AtmosphereModel::US1976) return us1976::kMaxAltitude_m;
  // (2.9,1) with T = 1 K: h·R = (T0 − 1)/L, solved for h as for kLegacyZeroT_m.
  constexpr double hR = (legacy1962::kT0_K - 1.0) / legacy1962::kLapse_Kpm;
  return hR * legacy1962::kRE_m / (legacy1962::kRE_m - hR);
}

double Atmosphere::min_altitude_m() const {
  return model_ == AtmosphereModel::US1976 ? us1976::kMinAltitude_m
                                           : legacy1962::kMinAltitude_m;
}

}  // namespace balsim
