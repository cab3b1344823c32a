// balsim — a dispersion specification and the dispersed vehicle of one sample
// (docs/dispersion.md documents the `dispersions:` section).
//
// A parameter is any numeric vehicle or environment value addressed by its key path in the
// vehicle file (launch.elevation_deg, motors[0].thrust_factor, stages[2].ignition_time_s,
// airframe.cg.r_m, ...), in the file's units (degrees for *_deg / *_dps keys). Its drawn value is
//   offset    nominal + d        (default)
//   relative  nominal · (1 + d)
//   absolute  d
// with d from the parameter's distribution. Beside plain parameters: the wind profile (a scale
// factor, a rotation of the horizontal wind about the vertical, and per-level horizontal
// perturbations that are a first-order Gauss–Markov sequence over the levels, correlation ρ
// between neighbouring levels), atmosphere deviations (ΔT %, Δp % added at every level), and
// failure modes per stage (no ignition with probability p; else early burnout with probability q
// at a fraction f ~ U(0, 1) of the burn).
//
// Sample i's draws use stream j = the parameter's position in the spec (random.hpp), so they
// depend only on (seed, i, j).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "balsim/model/vehicle.hpp"

namespace balsim::studies {

struct Distribution {
  enum class Kind { Normal, Uniform, Triangular, Discrete };
  Kind kind = Kind::Normal;
  double mean = 0.0, sigma = 0.0;          ///< normal
  std::optional<double> truncate_sigma;    ///< normal truncated at mean ± k σ
  double low = 0.0, mode = 0.0, high = 0.0; ///< uniform (low, high), triangular (low, mode, high)
  std::vector<double> values, probabilities;  ///< discrete
  /// Standard deviation of the distribution (truncation included).
  double stddev() const;
  /// Its mean.
  double expectation() const;
};

enum class Apply { Offset, Relative, Absolute };

/// A key path resolved once per study: the scalar it names in ANY Vehicle of the shape of the
/// one it was compiled on (the same motor types and stages up to `index`), reached without a
/// lookup — a function from (Vehicle, element index) to the field, one per key of the vehicle
/// file (src/studies/vehicle_parameters.cpp).
class ParamAccessor {
 public:
  using Getter = double& (*)(Vehicle&, std::size_t);
  ParamAccessor(Getter g, std::size_t index, bool angle) : get_(g), index_(index), angle_(angle) {}
  double& field(Vehicle& v) const { return get_(v, index_); }  ///< in Vehicle units
  double field(const Vehicle& v) const { return get_(const_cast<Vehicle&>(v), index_); }  ///< read only
  double get(const Vehicle& v) const;  ///< in file units, as get_parameter
  bool angle() const { return angle_; }  ///< the file gives degrees, the Vehicle holds radians

 private:
  Getter get_;
  std::size_t index_;
  bool angle_;
};
/// The accessor of a key path on `v` (std::nullopt when the path names no numeric parameter;
/// `why` receives the reason and the known keys at the failing level).
std::optional<ParamAccessor> compile_parameter(const Vehicle& v, const std::string& path, std::string* why = nullptr);
/// The value of a parameter in file units.
double get_parameter(const Vehicle& v, const std::string& path);
/// Sets a parameter given in file units (degrees via deg_to_rad, as the loader does).
void set_parameter(Vehicle& v, const std::string& path, double value);

struct Parameter {
  std::string path;
  Distribution dist;
  Apply apply = Apply::Offset;
  double nominal = 0.0;  ///< in file units
  int line = 0, column = 0;  ///< where the entry is, for messages
  /// `path` compiled on the nominal by parse_dispersions (a Parameter built otherwise is
  /// compiled on each use).
  std::optional<ParamAccessor> access;
};

struct WindDispersion {
  std::optional<Distribution> scale;         ///< factor on the whole profile (nominal 1)
  std::optional<Distribution> rotation_deg;  ///< rotation of the horizontal wind [deg]
  double level_sigma_mps = 0.0;              ///< σ of each level's w1, w2 perturbation [m/s]
  double level_correlation = 0.0;            ///< ρ between neighbouring levels
  bool active() const { return scale || rotation_deg || level_sigma_mps > 0.0; }
};

struct AtmosphereDispersion {
  std::optional<Distribution> temperature_pct, pressure_pct;  ///< added at every level [%]
};

struct FailureModes {
  std::size_t stage = 0;
  double no_ignition_probability = 0.0;
  double early_burnout_probability = 0.0;
};

struct DispersionSpec {
  std::vector<Parameter> parameters;
  WindDispersion wind;
  AtmosphereDispersion atmosphere;
  std::vector<FailureModes> failures;
  std::string source;       ///< file the spec came from
  std::string fingerprint;  ///< the section's text, canonical (resume checks it)
};

/// One sample's drawn values, in column order (sample_columns()).
struct Draw {
  std::vector<double> values;
};

/// Column names of the drawn values: parameter paths, wind.scale, wind.rotation_deg,
/// wind.level[k].dw1_mps / dw2_mps, atmosphere.dT_pct / dp_pct, stages[i].no_ignition (0/1),
/// stages[i].burn_fraction (1 = full burn).
std::vector<std::string> draw_columns(const DispersionSpec& s, const Vehicle& nominal);
/// Sample i's draws (pure function of seed, i and the spec) into `out`, whose storage is reused:
/// once it has held a draw of this spec, no allocation.
void draw_sample(const DispersionSpec& s, const Vehicle& nominal, std::uint64_t seed, std::uint64_t i, Draw& out);
/// The same, returned by value.
Draw draw_sample(const DispersionSpec& s, const Vehicle& nominal, std::uint64_t seed, std::uint64_t i);
/// The draws of the nominal vehicle (every parameter at its nominal, no failure).
Draw nominal_draw(const DispersionSpec& s, const Vehicle& nominal);
/// The vehicle a draw describes, written in place into `out`: a copy of `nominal`, or the
/// vehicle of an earlier apply_draw of the same spec and nominal. It first restores from the
/// nominal what a draw changes (the dispersed scalars; the wind and atmosphere arrays by
/// copy-assignment, which keeps their capacity; the failure stages' flags and burn fractions),
/// then applies `d`. An early burnout is the stage's Stage::burn_fraction (its motor's thrust
/// table cut at f·τ_last by the propulsion model), so the vehicle keeps the nominal's shape.
/// Throws InputError when the drawn vehicle is invalid (e.g. a negative mass): the runner
/// records that as the sample's failure.
void apply_draw(const DispersionSpec& s, const Vehicle& nominal, const Draw& d, Vehicle& out);
/// The same on a fresh copy of the nominal, returned by value.
Vehicle apply_draw(const DispersionSpec& s, const Vehicle& nominal, const Draw& d);

/// One thread's sample storage: after its first sample, draw_sample and apply_draw into it
/// allocate nothing (tests/test_sample_allocations.cpp).
struct SampleWorkspace {
  Draw draw;
  Vehicle vehicle;                      ///< the sample's vehicle, written in place
  explicit SampleWorkspace(const Vehicle& nominal);
  /// apply_draw of `draw` into `vehicle`.
  const Vehicle& apply(const DispersionSpec& s, const Vehicle& nominal);
};
/// True when one of the dispersed parameters breaks the axial symmetry the 'axisymmetric' and
/// 'nonrolling' formulations need (a radial cg, I_zz ≠ I_yy, a pseudo fin, thrust angles, ...).
bool breaks_symmetry(const DispersionSpec& s);

}  // namespace balsim::studies
