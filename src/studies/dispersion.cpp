// balsim — drawing one sample and applying it to the Vehicle (see include/balsim/studies/dispersion.hpp).
#include "balsim/studies/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/random.hpp"

namespace balsim::studies {

namespace {

// Streams (random.hpp): parameter j uses stream j; the others are fixed so that adding a
// parameter never changes the wind, atmosphere or failure draws.
constexpr std::uint32_t kWindScale = 1u << 20, kWindRotation = kWindScale + 1, kWindLevels = kWindScale + 2;
constexpr std::uint32_t kAtmT = kWindScale + 3, kAtmP = kWindScale + 4, kFailure = 1u << 21;
constexpr int kMaxRejections = 10000;
constexpr double kDeg = 180.0 / std::numbers::pi;

double draw(const Distribution& d, Stream& s) {
  using K = Distribution::Kind;
  switch (d.kind) {
    case K::Normal: {
      double z = s.next_normal();
      if (d.truncate_sigma) {  // rejection on the same stream (random.hpp)
        int n = 0;
        while (std::fabs(z) > *d.truncate_sigma) {
          if (++n > kMaxRejections) throw std::runtime_error("truncated normal: no draw within the truncation");
          z = s.next_normal();
        }
      }
      return d.mean + d.sigma * z;
    }
    case K::Uniform: return d.low + (d.high - d.low) * s.next_uniform();
    case K::Triangular: {  // inverse CDF
      const double u = s.next_uniform(), w = d.high - d.low;
      if (w == 0.0) return d.low;
      const double fc = (d.mode - d.low) / w;
      return u < fc ? d.low + std::sqrt(u * w * (d.mode - d.low)) : d.high - std::sqrt((1.0 - u) * w * (d.high - d.mode));
    }
    case K::Discrete: {
      const double u = s.next_uniform();
      double cum = 0.0;
      for (std::size_t i = 0; i < d.values.size(); ++i) {
        cum += d.probabilities[i];
        if (u < cum) return d.values[i];
      }
      return d.values.back();  // rounding of the cumulative sum
    }
  }
  return 0.0;
}

/// The Vehicle-unit value of parameter p for a drawn d (angles: the offset converted exactly as
/// the loader converts degrees).
double applied(const Parameter& p, double field, bool angle, double d) {
  switch (p.apply) {
    case Apply::Offset: return field + (angle ? deg_to_rad(d) : d);
    case Apply::Relative: return field * (1.0 + d);
    case Apply::Absolute: return angle ? deg_to_rad(d) : d;
  }
  return field;
}

std::size_t wind_levels(const DispersionSpec& s, const Vehicle& v) {
  return s.wind.level_sigma_mps > 0.0 ? v.wind.alt_m.size() : 0;
}

/// The parameter's accessor: compiled once per study by parse_dispersions, else here.
ParamAccessor accessor(const Parameter& p, const Vehicle& v) {
  if (p.access) return *p.access;
  std::string why;
  const auto a = compile_parameter(v, p.path, &why);
  if (!a) throw InputError(p.path, why);
  return *a;
}

}  // namespace

double Distribution::stddev() const {
  switch (kind) {
    case Kind::Normal: {
      if (!truncate_sigma) return sigma;
      const double k = *truncate_sigma;
      const double phi = std::exp(-0.5 * k * k) / std::sqrt(2.0 * std::numbers::pi);
      const double mass = 2.0 * normal_cdf(k) - 1.0;
      return sigma * std::sqrt(1.0 - 2.0 * k * phi / mass);
    }
    case Kind::Uniform: return (high - low) / std::sqrt(12.0);
    case Kind::Triangular:
      return std::sqrt((low * low + mode * mode + high * high - low * mode - low * high - mode * high) / 18.0);
    case Kind::Discrete: {
      const double m = expectation();
      double v = 0.0;
      for (std::size_t i = 0; i < values.size(); ++i) v += probabilities[i] * (values[i] - m) * (values[i] - m);
      return std::sqrt(v);
    }
  }
  return 0.0;
}

double Distribution::expectation() const {
  switch (kind) {
    case Kind::Normal: return mean;
    case Kind::Uniform: return 0.5 * (low + high);
    case Kind::Triangular: return (low + mode + high) / 3.0;
    case Kind::Discrete: {
      double m = 0.0;
      for (std::size_t i = 0; i < values.size(); ++i) m += probabilities[i] * values[i];
      return m;
    }
  }
  return 0.0;
}

std::vector<std::string> draw_columns(const DispersionSpec& s, const Vehicle& v) {
  std::vector<std::string> c;
  for (const auto& p : s.parameters) c.push_back(p.path);
  if (s.wind.scale) c.push_back("wind.scale");
  if (s.wind.rotation_deg) c.push_back("wind.rotation_deg");
  for (std::size_t k = 0; k < wind_levels(s, v); ++k) {
    c.push_back("wind.level[" + std::to_string(k) + "].dw1_mps");
    c.push_back("wind.level[" + std::to_string(k) + "].dw2_mps");
  }
  if (s.atmosphere.temperature_pct) c.push_back("atmosphere.dT_pct");
  if (s.atmosphere.pressure_pct) c.push_back("atmosphere.dp_pct");
  for (const auto& f : s.failures) {
    c.push_back(indexed_key("stages", f.stage) + ".no_ignition");
    c.push_back(indexed_key("stages", f.stage) + ".burn_fraction");
  }
  return c;
}

void draw_sample(const DispersionSpec& s, const Vehicle& v, std::uint64_t seed, std::uint64_t i, Draw& d) {
  d.values.clear();  // keeps the capacity
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const Parameter& p = s.parameters[j];
    Stream st(seed, i, static_cast<std::uint32_t>(j));
    const ParamAccessor a = accessor(p, v);
    const double x = applied(p, a.field(v), a.angle(), draw(p.dist, st));
    d.values.push_back(a.angle() ? x * kDeg : x);  // file units; apply_draw uses the exact x
  }
  const auto optional_draw = [&](const std::optional<Distribution>& dist, std::uint32_t stream) {
    if (!dist) return;
    Stream st(seed, i, stream);
    d.values.push_back(draw(*dist, st));
  };
  optional_draw(s.wind.scale, kWindScale);
  optional_draw(s.wind.rotation_deg, kWindRotation);
  const std::size_t L = wind_levels(s, v);
  if (L > 0) {  // first-order Gauss–Markov over the levels: e_k = ρ e_{k−1} + √(1−ρ²) σ z_k
    Stream st(seed, i, kWindLevels);
    const double rho = s.wind.level_correlation, sig = s.wind.level_sigma_mps, c = std::sqrt(1.0 - rho * rho);
    double e1 = 0.0, e2 = 0.0;
    for (std::size_t k = 0; k < L; ++k) {
      const double z1 = st.next_normal(), z2 = st.next_normal();
      e1 = k == 0 ? sig * z1 : rho * e1 + c * sig * z1;
      e2 = k == 0 ? sig * z2 : rho * e2 + c * sig * z2;
      d.values.push_back(e1);
      d.values.push_back(e2);
    }
  }
  optional_draw(s.atmosphere.temperature_pct, kAtmT);
  optional_draw(s.atmosphere.pressure_pct, kAtmP);
  for (const auto& f : s.failures) {
    Stream st(seed, i, kFailure + static_cast<std::uint32_t>(f.stage));
    const double u0 = st.uniform(0), u1 = st.uniform(1), u2 = st.uniform(2);
    const bool no_ign = u0 < f.no_ignition_probability;
    d.values.push_back(no_ign ? 1.0 : 0.0);
    d.values.push_back(!no_ign && u1 < f.early_burnout_probability ? u2 : 1.0);
  }
}

Draw draw_sample(const DispersionSpec& s, const Vehicle& v, std::uint64_t seed, std::uint64_t i) {
  Draw d;
  draw_sample(s, v, seed, i, d);
  return d;
}

Draw nominal_draw(const DispersionSpec& s, const Vehicle& v) {
  Draw d;
  for (const auto& p : s.parameters) d.values.push_back(accessor(p, v).get(v));
  if (s.wind.scale) d.values.push_back(1.0);
  if (s.wind.rotation_deg) d.values.push_back(0.0);
  for (std::size_t k = 0; k < 2 * wind_levels(s, v); ++k) d.values.push_back(0.0);
  if (s.atmosphere.temperature_pct) d.values.push_back(0.0);
  if (s.atmosphere.pressure_pct) d.values.push_back(0.0);
  for (std::size_t k = 0; k < s.failures.size(); ++k) {
    d.values.push_back(0.0);
    d.values.push_back(1.0);
  }
  return d;
}

void apply_draw(const DispersionSpec& s, const Vehicle& nominal, const Draw& d, Vehicle& v) {
  // Restore what an earlier draw changed; copy-assignment keeps every array's storage.
  for (const auto& f : s.failures) {
    v.stages[f.stage].failed = nominal.stages[f.stage].failed;
    v.stages[f.stage].burn_fraction = nominal.stages[f.stage].burn_fraction;
  }
  if (s.wind.active()) v.wind = nominal.wind;
  if (s.atmosphere.temperature_pct || s.atmosphere.pressure_pct) v.atmosphere = nominal.atmosphere;
  std::size_t c = 0;
  for (const auto& p : s.parameters) {
    const ParamAccessor a = accessor(p, nominal);
    double& field = a.field(v);
    field = a.field(nominal);
    const double x = d.values[c++];
    // Recompute the exact Vehicle-unit value where the draw is not the nominal itself, so that
    // a degree value written with 17 digits maps back to the same radians (deg_to_rad).
    if (x != a.get(nominal)) field = a.angle() ? deg_to_rad(x) : x;
  }
  WindSpec& w = v.wind;
  const double scale = s.wind.scale ? d.values[c++] : 1.0;
  const double rot = s.wind.rotation_deg ? deg_to_rad(d.values[c++]) : 0.0;
  if (s.wind.scale || s.wind.rotation_deg) {  // rotation about z_I (down): from x_I towards y_I
    const double cr = std::cos(rot), sr = std::sin(rot);
    for (std::size_t k = 0; k < w.alt_m.size(); ++k) {
      const double w1 = w.w1_mps[k], w2 = w.w2_mps[k];
      w.w1_mps[k] = scale * (cr * w1 - sr * w2);
      w.w2_mps[k] = scale * (sr * w1 + cr * w2);
      w.w3_mps[k] *= scale;
    }
  }
  for (std::size_t k = 0; k < wind_levels(s, nominal); ++k) {
    w.w1_mps[k] += d.values[c++];
    w.w2_mps[k] += d.values[c++];
  }
  AtmosphereSpec& at = v.atmosphere;
  if ((s.atmosphere.temperature_pct || s.atmosphere.pressure_pct) && at.dev_alt_m.empty()) {
    at.dev_alt_m = {0.0};  // one level: held constant at every altitude
    at.dev_temperature_pct = {0.0};
    at.dev_pressure_pct = {0.0};
  }
  if (s.atmosphere.temperature_pct) {
    const double x = d.values[c++];
    for (double& t : at.dev_temperature_pct) t += x;
  }
  if (s.atmosphere.pressure_pct) {
    const double x = d.values[c++];
    for (double& p : at.dev_pressure_pct) p += x;
  }
  for (const auto& f : s.failures) {
    Stage& st = v.stages[f.stage];
    const bool no_ign = d.values[c++] != 0.0;
    const double frac = d.values[c++];
    if (no_ign || frac <= 0.0) {  // a burn of 0 % is no thrust at all: the same as not igniting
      st.failed = true;
    } else if (frac < 1.0) {  // the thrust table cut at f·τ_last (Stage::burn_fraction)
      st.burn_fraction = frac;
    }
  }
  validate(v);
}

Vehicle apply_draw(const DispersionSpec& s, const Vehicle& nominal, const Draw& d) {
  Vehicle v = nominal;
  apply_draw(s, nominal, d, v);
  return v;
}

SampleWorkspace::SampleWorkspace(const Vehicle& nominal) : vehicle(nominal) {}

const Vehicle& SampleWorkspace::apply(const DispersionSpec& s, const Vehicle& nominal) {
  apply_draw(s, nominal, draw, vehicle);
  return vehicle;
}

bool breaks_symmetry(const DispersionSpec& s) {
  static const char* kKeys[] = {"cg.r_m",        "izz_kgm2",         "iyy_kgm2",          "pseudo_fin.",
                                "aerodynamics.cnr", "aerodynamics.cmq", "theta_deg",      "delta_deg",
                                "thrust_point.r_m", "case_cg.r_m",      "propellant_cg.r_m"};
  for (const auto& p : s.parameters)
    for (const char* k : kKeys)
      if (p.path.find(k) != std::string::npos) return true;
  return false;
}

}  // namespace balsim::studies
