// balsim — a flight's Problem: time events, state events, the shared step-end evaluation
// (see src/sim/flight_problem.hpp).
#include "flight_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "balsim/error.hpp"

namespace balsim {
namespace sim_detail {

/// Time derivatives of q̄ and Mach along the trajectory, for locating their maxima by root
/// finding: q̄' = ½ ρ_h ḣ V² + ρ V V̇, M' = V̇/a − V a_h ḣ / a², V̇ = V_air·(a_I − W_h ḣ)/V, with
/// the exact altitude derivatives ρ_h, a_h (Atmosphere::gradient) and W_h (Wind::slope_I).
struct MaxRates {
  double qbar_dot = 0.0, mach_dot = 0.0;
};

MaxRates max_rates(const SixDof& sys, const FlightPoint& fp) {
  MaxRates r;
  const Vec3 air_I = fp.v_I - fp.wind_I;
  const double V = air_I.norm();
  if (V == 0.0) return r;
  const AtmosphereGradient grad = sys.atmosphere().gradient(sys.atmosphere().clamp_to_flight_range(fp.altitude_m));
  // The wind profile's slope, in F_I (rotating Earth: local NED turned to F_I; the turn of the
  // local frame along the path is left out, a relative 1e-6 of W_h per km flown).
  const Vec3 W_h = sys.earth().flat() ? sys.wind().slope_I(fp.altitude_m)
                                      : Vec3(fp.earth.L_IN * sys.wind().slope_I(fp.altitude_m));
  const double hdot = fp.hdot_mps;
  const double Vdot = air_I.dot(fp.accel_I - W_h * hdot) / V;
  const double rho = fp.atm.density_kgpm3, a = fp.atm.sound_speed_mps;
  r.qbar_dot = 0.5 * grad.density_kgpm3_per_m * hdot * V * V + rho * V * Vdot;
  r.mach_dot = Vdot / a - V * grad.sound_speed_mps_per_m * hdot / (a * a);
  return r;
}

/// The flight's state-event functions, all from one SixDof::evaluate_dynamics at (t, y; branch):
///   liftoff      on the rail, the free axial acceleration rises through zero (2.7,1b);
///   rail_exit    s − s_G rises through zero (2.7,3);
///   apogee       the rate of descent −ḣ rises through zero (flat Earth: ż_I, z down);
///   max_qbar, max_mach   the time derivative falls through zero (a local maximum; maxima at a
///                discontinuity, e.g. at burnout, are rows of their own and the summary takes
///                the largest of all);
///   termination  the height above the launch point falls through ALTST (A1.2 item 7; WGS-84:
///                the height above the ellipsoid falls through h0 + ALTST);
///   rail_hold    sliding on the rail, the free axial acceleration falls through zero: held again,
///                so that u̇ = max(0, free u̇) on the rail exactly (2.7,1b);
///   model_ceiling, model_floor   the altitude reaches the atmosphere's flight range
///                [min_altitude_m, flight_ceiling_m] (terminal: status "model_range");
///   then (KinkSettings::mach) M − M_k for each Mach-table kink M_k (unnamed restart events).
class FlightEvents {
 public:
  enum Index : std::size_t {
    kLiftoff, kRailExit, kApogee, kMaxQbar, kMaxMach, kTermination, kRailHold, kCeiling, kFloor, kCount
  };
  FlightEvents(const SixDof& sys, std::vector<double> kinks) { reset(sys, std::move(kinks)); }
  /// Re-points the events at `sys` (a flight of a FlightWorkspace: the closures that hold this
  /// object stay as they are).
  void reset(const SixDof& sys, std::vector<double> kinks) {
    sys_ = &sys;
    S_ = sys.layout();
    launch_ = sys.vehicle().launch;
    alt_stop_m_ = sys.vehicle().sim.alt_stop_m;
    ceiling_m_ = sys.atmosphere().flight_ceiling_m();
    floor_m_ = sys.atmosphere().min_altitude_m();
    kinks_ = std::move(kinks);
  }
  std::size_t size() const noexcept { return kCount + kinks_.size(); }
  const std::vector<double>& kinks() const noexcept { return kinks_; }
  /// g[0 … size()): the named events in Index order, then the kinks.
  void all(double t, ConstVec y, const Branch& b, Vec g) const {
    FlightPoint fp;
    sys_->evaluate_dynamics(t, y, b, fp);
    at_point(fp, y, b, g);
  }
  /// The same from fp = evaluate_dynamics(t, y, b)'s flight point (SixDof::rhs_keeping_point).
  void at_point(const FlightPoint& fp, ConstVec y, const Branch& b, Vec g) const {
    const MaxRates rates = max_rates(*sys_, fp);
    const auto mode = static_cast<LaunchMode>(b.mode);
    const Vec3 r(y[S_.r_I], y[S_.r_I + 1], y[S_.r_I + 2]);  // = fp.r_I
    g[kLiftoff] = mode == LaunchMode::Held ? fp.udot_free : 1.0;
    g[kRailExit] = mode == LaunchMode::Free ? 1.0 : rail_distance(launch_, r) - launch_.rail_length_m;
    g[kApogee] = -fp.hdot_mps;  // flat Earth: ż_I
    g[kMaxQbar] = rates.qbar_dot;
    g[kMaxMach] = rates.mach_dot;
    g[kTermination] = fp.height_m - alt_stop_m_;  // flat Earth: −z_I − ALTST
    g[kRailHold] = mode == LaunchMode::Sliding ? fp.udot_free : 1.0;
    g[kCeiling] = ceiling_m_ - fp.altitude_m;
    g[kFloor] = fp.altitude_m - floor_m_;
    for (std::size_t k = 0; k < kinks_.size(); ++k) g[kCount + k] = fp.aero.mach - kinks_[k];
  }
  const SixDof& system() const noexcept { return *sys_; }

 private:
  const SixDof* sys_ = nullptr;
  StateLayout S_;
  LaunchSpec launch_;
  double alt_stop_m_ = 0.0, ceiling_m_ = 0.0, floor_m_ = 0.0;
  std::vector<double> kinks_;
};

/// The rhs keeping its flight point, and the flight events from it (SharedEvaluation): ARKODE's
/// root functions at a step's end follow its rhs there without a second flight-point evaluation.
class SharedFlightPoint final : public SharedEvaluation {
 public:
  explicit SharedFlightPoint(std::shared_ptr<const FlightEvents> ev) : ev_(std::move(ev)) {}
  /// The same object for another run (of this or another flight's Problem).
  void repoint(const std::shared_ptr<const FlightEvents>& ev) { ev_ = ev; }
  void rhs(double t, ConstVec y, Vec ydot, const Branch& b) override {
    ev_->system().rhs_keeping_point(t, y, ydot, b, fp_);
  }
  void events(double, ConstVec y, const Branch& b, Vec out) const override { ev_->at_point(fp_, y, b, out); }

 private:
  std::shared_ptr<const FlightEvents> ev_;
  FlightPoint fp_;
};

/// The Problem of a flight of `sys`, built into `p` (and `st`) in place: the vectors keep their
/// storage, the state events' closures are made once and re-pointed through st.events (a
/// Problem built on a fresh store is make_problem()'s). p.budget is left to the caller.
void build_problem(const SixDof& sys, double sample_dt, const KinkSettings& kinks, Problem& p, ProblemStore& st) {
  const Vehicle& v = sys.vehicle();
  const Propulsion& prop = sys.propulsion();
  const StateLayout S = sys.layout();
  p.system = &sys;
  p.y0.resize(S.size);
  sys.initial_state(p.y0);
  p.mode0 = static_cast<int>(sys.initial_mode());
  p.t0 = 0.0;
  p.t_end = v.sim.t_stop_s;
  p.sample_dt = sample_dt > 0.0 ? sample_dt : v.sim.sample_dt_s;
  p.burning = [&prop](double t) { return prop.burning(t); };
  if (!st.layout || !(*st.layout == S)) {
    p.state_names = S.names();
    p.state_groups = S.groups();
    st.layout = S;
  }

  // Named known-time events first; then every other discontinuity as a silent breakpoint.
  st.spare_time_events.recycle(p.time_events);
  st.named.clear();
  st.named.reserve(3 * v.stages.size());  // ignition, exhaustion, burnout: the most per stage
  const auto add = [&](double t) -> TimeEvent& {
    TimeEvent& e = st.spare_time_events.next(p.time_events);
    e.t = t;
    if (st.keep && e.name.capacity() < kEventNameRoom) e.name.reserve(kEventNameRoom);
    e.name.clear();
    e.terminal = false;
    e.handler = nullptr;
    return e;
  };
  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    const auto& stage = v.stages[i];
    if (stage.failed) continue;
    const double tig = prop.ignition_time(i), tbo = prop.burnout_time(i), tex = prop.exhaustion_time(i);
    add(tig).name.append("ignition:").append(stage.name);
    st.named.push_back(tig);
    if (std::isfinite(tex) && tex < tbo) {
      const std::size_t idx = S.m_prop + i;
      TimeEvent& e = add(tex);
      e.name.append("propellant_exhausted:").append(stage.name);
      e.handler = [idx](double, Vec y, int&) { y[idx] = 0.0; };
      st.named.push_back(tex);
    }
    add(tbo).name.append("burnout:").append(stage.name);
    st.named.push_back(tbo);
  }
  prop.discontinuity_times(st.discontinuities);
  for (double t : st.discontinuities) {
    const bool is_named = std::any_of(st.named.begin(), st.named.end(), [t](double n) { return n == t; });
    if (!is_named) add(t);
  }
  // Headroom, once: a later flight may have more time events than this first one (a dispersed
  // propellant load that runs out before burnout adds propellant_exhausted).
  if (st.keep)
    st.spare_time_events.top_up(p.time_events, p.time_events.size() + 16,
                                [](TimeEvent& e) { e.name.reserve(kEventNameRoom); });

  // The state events, in FlightEvents::Index order. Their g's share one flight point: each
  // g alone evaluates all of them (exactly as the batched g_all the integrators call).
  std::vector<double> kink_list = kinks.mach ? sys.aerodynamics().mach_kinks() : std::vector<double>{};
  if (st.events && st.events->kinks().size() == kink_list.size() && p.state_events.size() == st.events->size()) {
    st.events->reset(sys, std::move(kink_list));  // the closures below already hold it
    return;
  }
  st.events = std::make_shared<FlightEvents>(sys, std::move(kink_list));
  const std::shared_ptr<const FlightEvents> ev = st.events;
  const auto one = [ev](std::size_t i) {
    return [ev, i](double t, ConstVec y, const Branch& b) {
      if (ev->size() == FlightEvents::kCount) {
        std::array<double, FlightEvents::kCount> g;
        ev->all(t, y, b, g);
        return g[i];
      }
      std::vector<double> g(ev->size());
      ev->all(t, y, b, g);
      return g[i];
    };
  };
  const auto to_mode = [](LaunchMode m) {
    return [m](double, Vec, int& mode) { mode = static_cast<int>(m); };
  };
  p.state_events = {
      {"liftoff", Direction::Rising, one(FlightEvents::kLiftoff), false, to_mode(LaunchMode::Sliding)},
      {"rail_exit", Direction::Rising, one(FlightEvents::kRailExit), false, to_mode(LaunchMode::Free)},
      {"apogee", Direction::Rising, one(FlightEvents::kApogee), false, {}},
      {"max_qbar", Direction::Falling, one(FlightEvents::kMaxQbar), false, {}},
      {"max_mach", Direction::Falling, one(FlightEvents::kMaxMach), false, {}},
      {"termination", Direction::Falling, one(FlightEvents::kTermination), true, {}},
      {"rail_hold", Direction::Falling, one(FlightEvents::kRailHold), false, to_mode(LaunchMode::Held)},
      {kModelCeilingEvent, Direction::Falling, one(FlightEvents::kCeiling), true, {}},
      {kModelFloorEvent, Direction::Falling, one(FlightEvents::kFloor), true, {}}};
  for (std::size_t k = 0; k < ev->kinks().size(); ++k)  // Mach-table kinks: silent restarts
    p.state_events.push_back({"", Direction::Either, one(FlightEvents::kCount + k), false, {}, true});
  p.g_all = [ev](double t, ConstVec y, const Branch& b, Vec out) { ev->all(t, y, b, out); };
  p.shared_evaluation = [ev](std::unique_ptr<SharedEvaluation>& slot) {
    if (auto* kept = dynamic_cast<SharedFlightPoint*>(slot.get())) {
      kept->repoint(ev);  // a stepper kept by an IntegratorSession: no new object
      return;
    }
    slot = std::make_unique<SharedFlightPoint>(ev);
  };
}

}  // namespace sim_detail

Problem make_problem(const SixDof& sys, double sample_dt, const KinkSettings& kinks) {
  Problem p;
  sim_detail::ProblemStore st;
  st.keep = false;
  sim_detail::build_problem(sys, sample_dt, kinks, p, st);
  return p;
}

}  // namespace balsim
