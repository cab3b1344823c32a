// balsim — thrust, propellant flow, thrust forces and moments (SM 1081 §2.5–2.6, App. 2).
// Conventions and equations: include/balsim/physics/propulsion.hpp.
#include "balsim/physics/propulsion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "balsim/error.hpp"
#include "balsim/physics/table.hpp"

namespace balsim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string stage_key(std::size_t i) { return "stages[" + std::to_string(i) + "]"; }

void check_motor_type(const MotorType& m, std::size_t k) {
  struct Key {  // "motor_types[k]" + suffix, built only to throw
    std::size_t k;
    std::string operator+(const char* suffix) const { return "motor_types[" + std::to_string(k) + "]" + suffix; }
  } const key{k};
  const auto& x = m.thrust.x;
  const auto& y = m.thrust.y;
  if (x.size() < 2 || x.size() != y.size())
    throw InputError(key + ".thrust", "needs ≥ 2 (time, thrust) points of equal count");
  if (x.front() != 0.0) throw InputError(key + ".thrust", "table time must start at 0");
  for (std::size_t j = 0; j + 1 < x.size(); ++j)
    if (!(x[j + 1] > x[j])) throw InputError(key + ".thrust", "times must strictly increase");
  for (double T : y)
    if (!(T >= 0.0)) throw InputError(key + ".thrust", "thrust must be ≥ 0");
  if (!(m.isp_s > 0.0)) throw InputError(key + ".isp", "must be > 0");
  if (!(m.time_factor > 0.0)) throw InputError(key + ".time_factor", "must be > 0");
  if (!(m.thrust_factor >= 0.0)) throw InputError(key + ".thrust_factor", "must be ≥ 0");
  if (!(m.propellant_mass_kg >= 0.0)) throw InputError(key + ".propellant_mass", "must be ≥ 0");
}

/// Cumulative table impulse ∫_0^τ T_table on the segment containing τ (clamped to the table).
double cumulative(const std::vector<double>& tau, const std::vector<double>& thrust,
                  const std::vector<double>& slope, const std::vector<double>& cum, double q) {
  if (q <= tau.front()) return 0.0;
  if (q >= tau.back()) return cum.back();
  const std::size_t k = segment_index(tau, q);
  const double s = q - tau[k];
  return cum[k] + thrust[k] * s + 0.5 * slope[k] * s * s;
}

/// INTPL's segment (seed ~2385–2445), searched from the first: the first J with
/// (X − TX(J))·(X − TX(J+1)) − 0.0001 ≤ 0, else the last segment (listing switch
/// intpl_bracket_tolerance). The listing starts the search at the previous call's J (INIG, reset
/// per shot); for increasing X and a segment whose tolerance zone does not reach back past an
/// earlier segment's, the first match from the start is the same one.
std::size_t intpl_segment(const std::vector<double>& tx, double x) noexcept {
  const std::size_t n1 = tx.size() - 1;
  for (std::size_t j = 0; j < n1; ++j)
    if ((x - tx[j]) * (x - tx[j + 1]) - 0.0001 <= 0.0) return j;
  return n1 - 1;
}

}  // namespace

void cut_thrust_table(std::vector<double>& x, std::vector<double>& y, double f) {
  if (!(f < 1.0)) return;
  const double tc = f * x.back();
  const auto hi = std::upper_bound(x.begin(), x.end(), tc) - x.begin();
  const std::size_t j = std::clamp<std::size_t>(static_cast<std::size_t>(hi), 1, x.size() - 1);
  const double w = (tc - x[j - 1]) / (x[j] - x[j - 1]);
  const double yc = y[j - 1] + w * (y[j] - y[j - 1]);
  const auto keep = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), tc) - x.begin());
  x.resize(keep);
  y.resize(keep);
  x.push_back(tc);  // keep < the table's size: within its storage
  y.push_back(yc);
}

Propulsion::Propulsion(const Vehicle& v) { assign(v); }

void Propulsion::assign(const Vehicle& v) {
  for (std::size_t k = 0; k < v.motor_types.size(); ++k) check_motor_type(v.motor_types[k], k);

  stages_.resize(v.stages.size());  // kept elements keep their tables' storage
  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    const Stage& st = v.stages[i];
    if (st.motor_type < 0 || static_cast<std::size_t>(st.motor_type) >= v.motor_types.size())
      throw InputError(stage_key(i) + ".motor_type", "no such motor type");
    const MotorType& mt = v.motor_types[static_cast<std::size_t>(st.motor_type)];

    StageData& s = stages_[i];  // every member is set below
    if (v.listing.thrust_angles_swapped) {
      Stage geom = st;  // listing: DTHR in the role of δ_TH, ATHR in that of θ_TH (seed 1237–1248)
      std::swap(geom.thrust_theta_rad, geom.thrust_delta_rad);
      s.layout = expand_stage(geom, i);
    } else {
      s.layout = expand_stage(st, i);
    }
    s.tau = mt.thrust.x;  // copy-assignment: storage reused
    s.thrust = mt.thrust.y;
    s.full_points = s.tau.size();
    cut_thrust_table(s.tau, s.thrust, st.burn_fraction);  // an early burnout (dispersions)
    s.slope.reserve(s.full_points);  // room for the full table whether this flight cuts it or not
    s.cum.reserve(s.full_points);
    const std::size_t n = s.tau.size();
    s.slope.resize(n - 1);
    s.cum.assign(n, 0.0);
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const double dt = s.tau[j + 1] - s.tau[j];
      s.slope[j] = (s.thrust[j + 1] - s.thrust[j]) / dt;
      s.cum[j + 1] = s.cum[j] + 0.5 * (s.thrust[j] + s.thrust[j + 1]) * dt;  // trapezoid: exact
    }
    s.n_motors = static_cast<double>(s.layout.count);
    s.cthr = mt.thrust_factor;
    s.cthrt = mt.time_factor;
    s.isp_g0 = mt.isp_s * kIspG0;  // (2.5,4)
    s.flow_den = s.isp_g0 * s.cthrt;
    s.m_loaded = mt.propellant_mass_kg;
    s.failed = st.failed;
    s.offset_roll = !v.listing.no_thrust_offset_roll;
    s.intpl = v.listing.intpl_bracket_tolerance;
    s.burnout_inclusive = v.listing.burnout_inclusive;
    s.plume_drag = st.plume_drag;
    s.plume_normal = st.plume_normal;
    s.plume_cp = st.plume_cp;

    if (s.failed) {
      s.t_ig = s.t_bo = s.t_ex = kInf;
    } else {
      s.t_ig = st.ignition_time_s;
      s.t_bo = s.t_ig + s.cthrt * s.tau.back();
      s.t_ex = kInf;
      const double target = s.m_loaded * s.isp_g0;  // table impulse that uses up the propellant
      // Listing switch negative_propellant: WTSD follows the table, WTS may go negative (no t_ex).
      if (s.cum.back() > target && !v.listing.negative_propellant) {
        // First segment whose end reaches the target: cum[k] ≤ target < cum[k+1] (cum is
        // non-decreasing since T ≥ 0). Solve cum[k] + T_k σ + ½ a σ² = target for σ ≥ 0 in the
        // cancellation-free form σ = 2c/(T_k + √(T_k² + 2ac)).
        std::size_t k = 0;
        while (k + 2 < n && s.cum[k + 1] <= target) ++k;
        const double c = target - s.cum[k];
        const double b = s.thrust[k], a = s.slope[k];
        double sigma = 0.0;
        if (c > 0.0) {
          const double disc = std::max(0.0, b * b + 2.0 * a * c);
          sigma = 2.0 * c / (b + std::sqrt(disc));
        }
        sigma = std::clamp(sigma, 0.0, s.tau[k + 1] - s.tau[k]);
        s.t_ex = s.t_ig + s.cthrt * (s.tau[k] + sigma);
      }
    }
  }

  std::size_t n_warnings = 0;  // each warning string reuses the storage of the one before
  for (std::size_t k = 0; k < v.motor_types.size(); ++k) {
    const MotorType& mt = v.motor_types[k];
    double impulse = 0.0;
    for (std::size_t j = 0; j + 1 < mt.thrust.x.size(); ++j)
      impulse += 0.5 * (mt.thrust.y[j] + mt.thrust.y[j + 1]) * (mt.thrust.x[j + 1] - mt.thrust.x[j]);
    const double burnable = impulse / (mt.isp_s * kIspG0);
    const double loaded = mt.propellant_mass_kg;
    if (std::abs(burnable - loaded) > 0.01 * loaded) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "motor type '%s': loaded propellant %.6g kg but thrust-table impulse/(Isp g0) "
                    "= %.6g kg (%+.2f %%); %s",
                    mt.name.c_str(), loaded, burnable,
                    loaded > 0.0 ? 100.0 * (burnable - loaded) / loaded : 100.0,
                    burnable > loaded ? "propellant flow stops at exhaustion, thrust follows the table"
                                      : "the remainder stays in the motor after burnout");
      if (n_warnings < warnings_.size()) warnings_[n_warnings].assign(buf);
      else warnings_.emplace_back(buf);
      ++n_warnings;
    }
  }
  warnings_.resize(n_warnings);
}

const Propulsion::StageData& Propulsion::at(std::size_t i) const {
  if (i >= stages_.size()) throw std::out_of_range("Propulsion: stage index out of range");
  return stages_[i];
}

bool Propulsion::table_thrust(const StageData& s, double t_branch, double t, double& T_table,
                              bool& flowing) noexcept {
  if (std::isnan(t_branch)) t_branch = t;
  if (s.failed || !(t_branch >= s.t_ig)) return false;
  if (s.burnout_inclusive) {  // 304: IF(TIME-TIG(I)-TTHRT(L,K)*CTHRT(K)) 304,304,301
    if (t_branch - s.t_ig - s.tau.back() * s.cthrt > 0.0) return false;
  } else if (!(t_branch < s.t_bo)) {
    return false;
  }
  const double tau_b = (t_branch - s.t_ig) / s.cthrt;
  const std::size_t k = s.intpl ? intpl_segment(s.tau, tau_b) : segment_index(s.tau, tau_b);
  const double tau = (t - s.t_ig) / s.cthrt;  // the branch's linear piece, evaluated at t
  if (s.intpl)  // INTPL: Y = TY(J) + DTY*(X-TX(J))/(TX(J+1)-TX(J)), in its order of operations
    T_table = s.thrust[k] + (s.thrust[k + 1] - s.thrust[k]) * (tau - s.tau[k]) / (s.tau[k + 1] - s.tau[k]);
  else
    T_table = s.thrust[k] + s.slope[k] * (tau - s.tau[k]);
  flowing = t_branch < s.t_ex;
  return true;
}

StageState Propulsion::stage_at(std::size_t i, double t_branch, double t) const {
  const StageData& s = at(i);
  StageState out;
  double T_table = 0.0;
  bool flowing = false;
  if (!table_thrust(s, t_branch, t, T_table, flowing)) return out;
  out.burning = true;
  out.thrust_N = s.n_motors * s.cthr * T_table;                             // CTHR · T_table
  out.flow_kgps = flowing ? s.n_motors * T_table / s.flow_den : 0.0;  // (2.5,4)
  return out;
}

void Propulsion::flows(double t_branch, double t, std::span<double> out) const {
  if (out.size() < stages_.size()) throw std::invalid_argument("Propulsion::flows: out shorter than stage count");
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const StageData& s = stages_[i];
    double T_table = 0.0;
    bool flowing = false;
    const bool on = table_thrust(s, t_branch, t, T_table, flowing);
    out[i] = on && flowing ? s.n_motors * T_table / s.flow_den : 0.0;  // as stage_at
  }
}

void Propulsion::add_stage(std::size_t i, double T_table, const Eigen::Vector3d& cg_R, ThrustOutput& out,
                           double& latest_ignition) const noexcept {
  const StageData& s = stages_[i];
  out.any_burning = true;
  if (s.t_ig >= latest_ignition) {  // most recently ignited; ties → the last listed
    latest_ignition = s.t_ig;
    out.plume_drag = s.plume_drag;
    out.plume_normal = s.plume_normal;
    out.plume_cp = s.plume_cp;
  }
  const double T = s.cthr * T_table;  // per motor
  for (const MotorGeometry& m : s.layout.active()) {
    const Eigen::Vector3d F = T * m.direction_B;                          // (A2,4)
    const Eigen::Vector3d r = R_to_B(m.thrust_point_R - cg_R);           // (A2,6), (A2,8)
    out.force_B += F;
    Eigen::Vector3d arm = r.cross(F);                                    // (A2,7), (A2,9)
    // Listing switch no_thrust_offset_roll: EML = Σ THR·TORQL·CFX (seed 1250, 1490), then
    // EML = EML − FEZ·YCGT − FEY·ZCGT (seed ~1680, NOROL = −1; YCGT = ZCGT = 0 otherwise): of
    // r × F only the roll moment of the force at the F_R origin about the off-axis cg remains.
    if (!s.offset_roll) arm.x() = R_to_B(-cg_R).cross(F).x();
    out.moment_B += arm + m.nozzle_torque_m * F;                         // + (A2,5)
    out.thrust_N += std::abs(T);
  }
}

void Propulsion::evaluate(double t_branch, double t, const Eigen::Vector3d& cg_R,
                          ThrustOutput& out, std::span<double> flow_per_stage) const {
  if (!flow_per_stage.empty() && flow_per_stage.size() < stages_.size())
    throw std::invalid_argument("Propulsion::evaluate: flow_per_stage shorter than stage count");
  out = ThrustOutput{};
  double latest_ignition = -kInf;
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const StageData& s = stages_[i];
    double T_table = 0.0;
    bool flowing = false;
    const bool on = table_thrust(s, t_branch, t, T_table, flowing);
    if (!flow_per_stage.empty())
      flow_per_stage[i] = on && flowing ? s.n_motors * T_table / s.flow_den : 0.0;
    if (on) add_stage(i, T_table, cg_R, out, latest_ignition);
  }
}

void Propulsion::read(double t_branch, double t, std::span<StageReading> readings,
                      std::span<double> flow_per_stage) const {
  if (readings.size() < stages_.size() || flow_per_stage.size() < stages_.size())
    throw std::invalid_argument("Propulsion::read: readings or flow_per_stage shorter than stage count");
  if (std::isnan(t_branch)) t_branch = t;  // as table_thrust(), once for every stage
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const StageData& s = stages_[i];
    StageReading& r = readings[i];
    r.table_N = 0.0;
    r.flowing = false;
    r.on = false;
    flow_per_stage[i] = 0.0;
    // table_thrust()'s burning test first (a failed stage has t_ig = t_bo = +inf): most stages
    // of a multistage vehicle are idle at any time, and they need nothing else.
    if (!(t_branch >= s.t_ig && t_branch < s.t_bo)) continue;
    r.on = table_thrust(s, t_branch, t, r.table_N, r.flowing);
    if (r.on && r.flowing) flow_per_stage[i] = s.n_motors * r.table_N / s.flow_den;  // as flows()
  }
}

void Propulsion::evaluate(std::span<const StageReading> readings, const Eigen::Vector3d& cg_R,
                          ThrustOutput& out) const {
  if (readings.size() < stages_.size())
    throw std::invalid_argument("Propulsion::evaluate: readings shorter than stage count");
  out = ThrustOutput{};
  double latest_ignition = -kInf;
  for (std::size_t i = 0; i < stages_.size(); ++i)
    if (readings[i].on) add_stage(i, readings[i].table_N, cg_R, out, latest_ignition);
}

std::vector<double> Propulsion::discontinuity_times() const {
  std::vector<double> out;
  discontinuity_times(out);
  return out;
}

void Propulsion::discontinuity_times(std::vector<double>& out) const {
  out.clear();
  std::size_t most = 0;  // failed stages and full tables counted: the same room for every flight of a shape
  for (const StageData& s : stages_) most += s.full_points + 1;
  out.reserve(most);
  for (const StageData& s : stages_) {
    if (s.failed) continue;
    for (double tau : s.tau) out.push_back(s.t_ig + s.cthrt * tau);  // includes t_ig and t_bo
    if (std::isfinite(s.t_ex)) out.push_back(s.t_ex);
  }
  std::sort(out.begin(), out.end());
  std::size_t kept = 0;  // merged in place: a time is kept when it is far enough from the last kept
  for (double x : out)
    if (kept == 0 || x - out[kept - 1] > 1e-12 * std::max(1.0, std::abs(x))) out[kept++] = x;
  out.resize(kept);
}

double Propulsion::ignition_time(std::size_t i) const { return at(i).t_ig; }
double Propulsion::burnout_time(std::size_t i) const { return at(i).t_bo; }
double Propulsion::exhaustion_time(std::size_t i) const { return at(i).t_ex; }

namespace {

// FSMOT = FLOAT(1+NMOT(I)/2)/FLOAT(NMOT(I)), set at 304 for burning stages only (seed ~1480).
double stage_fsmot(double n_motors) {
  const int n = static_cast<int>(n_motors);
  return static_cast<double>(1 + n / 2) / static_cast<double>(n);
}

}  // namespace

double Propulsion::listing_fsmot_pass(double t, double carry, std::span<double> out) const noexcept {
  if (stages_.empty()) return carry;
  if (std::isnan(carry)) carry = stage_fsmot(stages_.back().n_motors);  // DO 500: the last stage's
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const StageData& s = stages_[i];
    // 302/304: IF(TIME−TIG(I)) 301,302,302; IF(TIME−TIG(I)−TTHRT(L,K)·CTHRT(K)) 304,304,301.
    if (!s.failed && t - s.t_ig >= 0.0 && t - s.t_ig - s.tau.back() * s.cthrt <= 0.0) carry = stage_fsmot(s.n_motors);
    if (i < out.size()) out[i] = carry;
  }
  return carry;
}

void Propulsion::listing_fsmot(double t, std::span<double> out) const noexcept {
  if (stages_.empty()) return;
  // The value the previous passes left: the highest-numbered stage among those that burned
  // most recently before t; nothing burned yet: the last stage's (DO 500 loop).
  double carry = stage_fsmot(stages_.back().n_motors), latest = -kInf;
  for (const StageData& s : stages_) {
    if (s.failed || !(s.t_ig < t)) continue;
    const double last = std::min(s.t_bo, t);
    if (last >= latest) {
      latest = last;
      carry = stage_fsmot(s.n_motors);
    }
  }
  listing_fsmot_pass(t, carry, out);
}

bool Propulsion::burning(double t) const noexcept {
  for (const StageData& s : stages_)
    if (!s.failed && t >= s.t_ig && t < s.t_bo) return true;
  return false;
}

double Propulsion::total_impulse(std::size_t i) const {
  const StageData& s = at(i);
  return s.failed ? 0.0 : s.n_motors * s.cthr * s.cthrt * s.cum.back();
}

double Propulsion::propellant_consumed(std::size_t i) const {
  const StageData& s = at(i);
  return s.failed ? 0.0 : s.n_motors * std::min(s.m_loaded, s.cum.back() / s.isp_g0);
}

double Propulsion::loaded_propellant(std::size_t i) const {
  const StageData& s = at(i);
  return s.n_motors * s.m_loaded;
}

double Propulsion::propellant_remaining(std::size_t i, double t) const {
  const StageData& s = at(i);
  if (s.failed || !(t > s.t_ig)) return s.n_motors * s.m_loaded;
  const double used = cumulative(s.tau, s.thrust, s.slope, s.cum, (t - s.t_ig) / s.cthrt) / s.isp_g0;
  return s.n_motors * std::max(0.0, s.m_loaded - used);
}

const StageLayout& Propulsion::layout(std::size_t i) const { return at(i).layout; }

}  // namespace balsim
