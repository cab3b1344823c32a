#include "balsim/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <cmath>
#include <functional>
#include <optional>
#include <string_view>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/integrators/integrator.hpp"
#include "balsim/integrators/recycler.hpp"
#include "balsim/integrators/session.hpp"
#include "balsim/legacy/legacy_loop.hpp"
#include "balsim/sim/run_budget.hpp"
#include "balsim/sim/sanity.hpp"

namespace balsim {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

double speed(const FlightPoint& fp) { return fp.v_I.norm(); }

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

const char* atmosphere_name(const Vehicle& v) {
  return v.atmosphere.model == AtmosphereModel::US1976 ? "US1976" : "Legacy1962";
}

}  // namespace

const char* integrator_name(IntegratorKind k) { return integrator_info(k).name; }

const std::vector<Column>& trajectory_columns() {
  static const std::vector<Column> cols = {
      {"t", "s"},          {"x", "m"},           {"y", "m"},          {"z", "m"},
      {"altitude", "m"},   {"height", "m"},      {"speed", "m/s"},    {"airspeed", "m/s"},
      {"vx", "m/s"},       {"vy", "m/s"},        {"vz", "m/s"},       {"u", "m/s"},
      {"v", "m/s"},        {"w", "m/s"},         {"p", "deg/s"},      {"q", "deg/s"},
      {"r", "deg/s"},      {"phi", "deg"},       {"theta", "deg"},    {"psi", "deg"},
      {"alpha", "deg"},    {"beta", "deg"},      {"mach", "-"},       {"qbar", "Pa"},
      {"mass", "kg"},      {"thrust", "N"},      {"drag", "N"},       {"xcg", "m"},
      {"ycg", "m"},        {"zcg", "m"},         {"ixx", "kg*m^2"},   {"iyy", "kg*m^2"},
      {"izz", "kg*m^2"},   {"density", "kg/m^3"}, {"sound_speed", "m/s"}, {"wind_x", "m/s"},
      {"wind_y", "m/s"},   {"wind_z", "m/s"},    {"rail_s", "m"},     {"aspect_azimuth", "deg"},
      {"aspect_elevation", "deg"}, {"launch_mode", "-"}};
  return cols;
}

std::size_t trajectory_column(const std::string& name) {
  const auto& cols = trajectory_columns();
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return i;
  throw std::logic_error("trajectory column '" + name + "' missing");
}

void trajectory_row(const FlightPoint& fp, const Vehicle& v, std::vector<double>& row) {
  // Aspect angles (2.10,3): observer frame F_T rotated ψ_T about z_I. Azimuth atan2(y_T, x_T);
  // elevation atan2(−z_T, √(x_T² + y_T²)) (the report's arctan(−z_T/x_T) is the same for a
  // target in front of the observer and x_T ≫ y_T; ours is valid in every quadrant).
  const auto& o = v.observer;
  const double dx = fp.r_I.x() - o.x_m, dy = fp.r_I.y() - o.y_m, dz = fp.r_I.z() - o.z_m;
  const double xT = dx * std::cos(o.psi_rad) + dy * std::sin(o.psi_rad);
  const double yT = -dx * std::sin(o.psi_rad) + dy * std::cos(o.psi_rad);
  const double aspect_az = std::atan2(yT, xT), aspect_el = std::atan2(-dz, std::hypot(xT, yT));
  const auto& m = fp.mass;
  // physics listing1983: thrust is |F_T| — what OUTPU's table 4 prints as FX-, FY-, FZ-THR (for a
  // stage of 2 or 3 motors FX-THR alone, its axial sum); balsim's Σ|T| over the motors the
  // listing does not print (docs/legacy.md §7).
  const double thrust = v.listing.any() ? fp.thrust.force_B.norm() : fp.thrust.thrust_N;
  row = {fp.t, fp.r_I.x(), fp.r_I.y(), fp.r_I.z(), fp.altitude_m, fp.height_m, speed(fp), fp.aero.V,
         fp.v_I.x(), fp.v_I.y(), fp.v_I.z(), fp.v_B.x(), fp.v_B.y(), fp.v_B.z(),
         fp.w_B.x() * kDeg, fp.w_B.y() * kDeg, fp.w_B.z() * kDeg,
         fp.euler.phi * kDeg, fp.euler.theta * kDeg, fp.euler.psi * kDeg,
         fp.aero.alpha * kDeg, fp.aero.beta * kDeg, fp.aero.mach, fp.aero.qbar,
         m.mass_kg, thrust, fp.aero.drag_N, m.cg_R.x(), m.cg_R.y(), m.cg_R.z(),
         m.inertia_B(0, 0), m.inertia_B(1, 1), m.inertia_B(2, 2),
         fp.atm.density_kgpm3, fp.atm.sound_speed_mps, fp.wind_I.x(), fp.wind_I.y(), fp.wind_I.z(),
         fp.rail_s_m, aspect_az * kDeg, aspect_el * kDeg, static_cast<double>(static_cast<int>(fp.mode))};
  if (v.earth.model == EarthModel::Wgs84) {  // geodetic_columns(), after the common ones
    const Vec3 v_N = fp.earth.L_IN.transpose() * fp.v_I;
    row.insert(row.end(), {fp.earth.latitude_rad * kDeg, fp.earth.longitude_rad * kDeg, v_N.x(), v_N.y(), v_N.z()});
  }
}

const std::vector<Column>& geodetic_columns() {
  static const std::vector<Column> cols = {{"latitude", "deg"}, {"longitude", "deg"},
                                           {"v_north", "m/s"},  {"v_east", "m/s"},
                                           {"v_down", "m/s"}};
  return cols;
}

std::vector<Column> row_columns(const Vehicle& v) {
  std::vector<Column> cols = trajectory_columns();
  if (v.earth.model == EarthModel::Wgs84) cols.insert(cols.end(), geodetic_columns().begin(), geodetic_columns().end());
  return cols;
}

std::size_t row_column(const Vehicle& v, const std::string& name) {
  const std::vector<Column> cols = row_columns(v);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return i;
  throw std::logic_error("trajectory column '" + name + "' missing");
}

namespace {

/// What build_problem() keeps of a flight's Problem for the next one (FlightWorkspace).
struct ProblemStore {
  /// Kept for further flights (a FlightWorkspace): room is made for what later flights may
  /// need (event names); false for one flight (make_problem(), simulate() without a workspace).
  bool keep = true;
  std::shared_ptr<FlightEvents> events;  ///< shared with the state events' closures
  std::optional<StateLayout> layout;     ///< that of state_names / state_groups
  std::vector<double> named, discontinuities;
  Recycler<TimeEvent> spare_time_events;
};

/// Room for a time event's name ("propellant_exhausted:" and a stage name of up to 26
/// characters) reserved once per slot, so that names moving between slots from flight to
/// flight (a failed stage drops its events) need no new storage.
constexpr std::size_t kEventNameRoom = 48;
/// Event records a workspace makes room for at its first flight (a flight records 10–30).
constexpr std::size_t kPreparedEvents = 64;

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

}  // namespace

Problem make_problem(const SixDof& sys, double sample_dt, const KinkSettings& kinks) {
  Problem p;
  ProblemStore st;
  st.keep = false;
  build_problem(sys, sample_dt, kinks, p, st);
  return p;
}

RunBudget effective_budget(const RunOptions& opt) {
  if (opt.integrator == IntegratorKind::Legacy) return {};
  RunBudget b = opt.budget;
  if (b.max_steps == 0 && integrator_info(opt.integrator).adaptive) b.max_steps = kDefaultStepBudget;
  return b;
}

struct FlightWorkspace::Impl {
  Problem problem;
  ProblemStore store;
  IntegratorSettings settings;
  std::vector<double> row, last_y;
  Recycler<EventRecord> events;
  Recycler<StageSummary> stages;
};

FlightWorkspace::FlightWorkspace() : impl_(std::make_unique<Impl>()) {}
FlightWorkspace::~FlightWorkspace() = default;
FlightWorkspace::FlightWorkspace(FlightWorkspace&&) noexcept = default;
FlightWorkspace& FlightWorkspace::operator=(FlightWorkspace&&) noexcept = default;

namespace {

/// `res` as a default FlightResult, its storage kept (strings, the stage and event lists).
void clear_result(FlightResult& res, FlightWorkspace::Impl& w) {
  res.rows.clear();
  res.row_event.clear();
  res.row_state.clear();
  res.row_mode.clear();
  w.events.recycle(res.events);
  if (w.store.keep) w.events.prepare(res.events, kPreparedEvents, [](EventRecord& e) { e.name.reserve(kEventNameRoom); });
  FlightSummary& sum = res.summary;
  std::string status = std::move(sum.status), message = std::move(sum.message);
  std::vector<StageSummary> stages = std::move(sum.stages);
  w.stages.recycle(stages);
  sum = FlightSummary{};
  sum.status = std::move(status);
  sum.status.clear();
  sum.message = std::move(message);
  sum.message.clear();
  sum.stages = std::move(stages);
  res.y_final.clear();
}

/// simulate() on a workspace: the one flight path (simulate() runs it on a fresh one).
void fly(const SixDof& sys, const RunOptions& opt, IntegratorSession* session, FlightWorkspace::Impl& w,
         FlightResult& res) {
  const Vehicle& v = sys.vehicle();
  clear_result(res, w);
  res.warnings = sys.propulsion().warnings();
  // Kink events serve error-controlled steps only (KinkSettings).
  Problem& p = w.problem;
  build_problem(sys, opt.sample_dt, integrator_info(opt.integrator).adaptive ? opt.kinks : KinkSettings{}, p, w.store);
  p.budget = effective_budget(opt);
  // Without rows the samples are dropped unread: no grid, so the driver does not evaluate the
  // dense output for them (≈ 11 % of an ERK dispersion flight). Steps never depend on samples;
  // the legacy loop takes its output interval from p.sample_dt.
  if (!opt.record_rows && opt.integrator != IntegratorKind::Legacy) p.sample_dt = 0.0;

  auto& sum = res.summary;
  std::vector<double>& row = w.row;
  double max_alt = -1e300, max_alt_t = 0.0;
  std::vector<double>& last_y = w.last_y;
  last_y.clear();
  double last_t = 0.0;
  int last_mode = 0;
  // The end of the flight: the Final record, or after a failure the last good state.
  const auto fill_final = [&](const FlightPoint& fp, double t) {
    sum.final_mass_kg = fp.mass.mass_kg;
    sum.flight_time_s = t;
    sum.range_m = fp.r_I.x() - v.launch.x0_m;
    sum.cross_range_m = fp.r_I.y() - v.launch.y0_m;
    sum.impact_speed_mps = speed(fp);
    if (!sys.earth().flat()) {
      const GeodesicLine g = sys.earth().geodesic_from_site(fp.earth.latitude_rad, fp.earth.longitude_rad);
      sum.geodetic = FlightSummary::Geodetic{fp.earth.latitude_rad, fp.earth.longitude_rad, fp.altitude_m,
                                             g.distance_m, g.azimuth_rad};
    }
  };
  const auto record = [&](const Record& r) {
    last_y.assign(r.y.begin(), r.y.end());
    last_t = r.t;
    last_mode = r.mode;
    if (!opt.record_rows && r.kind == RecordKind::Sample) return;
    FlightPoint fp;
    Branch b;  // rows show the value at t itself (right limit at a discontinuity)
    b.mode = r.mode;
    if (r.held != nullptr) sys.evaluate(r.t, r.y, b, fp, {}, *r.held);  // the legacy block's terms
    else sys.evaluate(r.t, r.y, b, fp);
    if (opt.record_rows) {
      trajectory_row(fp, v, row);
      res.rows.push_back(row);
      res.row_state.emplace_back(r.y.begin(), r.y.end());
      res.row_mode.push_back(r.mode);
      res.row_event.push_back(r.kind == RecordKind::Event && r.event_name ? *r.event_name
                            : r.kind == RecordKind::Initial                ? "start"
                            : r.kind == RecordKind::Final                  ? "end"
                                                                           : "");
    }
    if (fp.aero.mach > sum.max_mach) { sum.max_mach = fp.aero.mach; sum.max_mach_time_s = r.t; }
    if (fp.aero.qbar > sum.max_qbar_pa) { sum.max_qbar_pa = fp.aero.qbar; sum.max_qbar_time_s = r.t; }
    if (fp.altitude_m > max_alt) { max_alt = fp.altitude_m; max_alt_t = r.t; }
    if (r.kind == RecordKind::Event && r.event_name) {
      const std::string& name = *r.event_name;
      EventRecord& e = w.events.next(res.events);
      e.name = name;
      e.t_s = r.t;
      e.altitude_m = fp.altitude_m;
      e.speed_mps = speed(fp);
      e.mach = fp.aero.mach;
      if (name == "apogee" && (!sum.apogee_from_event || fp.altitude_m > sum.apogee_m)) {
        sum.apogee_from_event = true;
        sum.apogee_m = fp.altitude_m;
        sum.apogee_time_s = r.t;
      } else if (name == "rail_exit" && !sum.rail_exit_time_s) {
        sum.rail_exit_time_s = r.t;
        sum.rail_exit_speed_mps = speed(fp);
      } else if (name == "liftoff" && !sum.liftoff_time_s) {
        sum.liftoff_time_s = r.t;
      } else if (name.rfind("burnout:", 0) == 0) {
        for (auto& st : sum.stages)
          if (std::string_view(name).substr(8) == st.name) {  // "burnout:" + the stage's name
            st.burnout_time_s = r.t;
            st.burnout_speed_mps = speed(fp);
            st.burnout_altitude_m = fp.altitude_m;
            st.burnout_mach = fp.aero.mach;
            st.burnout_static_margin_cal = static_margin_calibres(fp.aero.xcp_m, fp.mass.cg_R.x(), v.aero.ref_diameter_m);
          }
      }
    }
    if (r.kind == RecordKind::Initial) {
      sum.initial_mass_kg = fp.mass.mass_kg;
      sum.launch_static_margin_cal = static_margin_calibres(fp.aero.xcp_m, fp.mass.cg_R.x(), v.aero.ref_diameter_m);
    }
    if (r.kind == RecordKind::Final) fill_final(fp, r.t);
  };
  // A reference to the lambda: std::function holds it without allocating.
  const Recorder rec = std::ref(record);
  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    StageSummary& st = w.stages.next(sum.stages);
    std::string name = std::move(st.name);  // every member reset; the name keeps its storage
    st = StageSummary{};
    st.name = std::move(name);
    st.name = v.stages[i].name;
    st.failed = v.stages[i].failed;
    st.ignition_time_s = v.stages[i].ignition_time_s;
    sum.propellant_loaded_kg += v.motor_types[v.stages[i].motor_type].propellant_mass_kg * v.stages[i].motor_count;
  }

  // The integrators end a run whose step leaves a model's range themselves; this catches what
  // escapes them (the first step of the legacy loop, a recorder call): the run ends on the last
  // recorded state.
  const auto step_failed = [&](const char* method, const OutOfModelRange& e) {
    res.integration.status = Status::SolverFailure;
    res.integration.message = step_left_model_range(method, last_t, e.what());
    res.integration.t_final = last_t;
    res.integration.y_final = last_y;
    res.integration.mode_final = last_mode;
  };
  switch (opt.integrator) {
    case IntegratorKind::Cvode:
    case IntegratorKind::Erk:
    case IntegratorKind::Rk4: {
      IntegratorSettings& is = w.settings;  // assigned member by member: the ERK table name keeps its storage
      is.kind = opt.integrator;
      is.cvode = opt.cvode;
      is.erk = opt.erk;
      is.rk4 = opt.rk4;
      if (is.rk4.dt_burn <= 0.0) is.rk4.dt_burn = v.sim.dt_burn_s;
      if (is.rk4.dt_coast <= 0.0) is.rk4.dt_coast = v.sim.dt_coast_s;
      try {
        if (session) session->integrate(p, is, rec, res.integration);
        else res.integration = integrate(p, is, rec);
      } catch (const OutOfModelRange& e) {
        if (integrator_info(opt.integrator).adaptive) throw;
        step_failed(integrator_name(opt.integrator), e);
      }
      break;
    }
    case IntegratorKind::Legacy: {
      LegacySettings ls = opt.legacy;
      if (ls.output_dt <= 0.0) ls.output_dt = p.sample_dt;
      LegacyTotals tot;
      try {
        res.integration = integrate_legacy(sys, ls, rec, &tot);
        if (res.integration.status == Status::SolverFailure) break;  // the last good state, below
        // The summary holds what OUTAB prints (docs/legacy.md), not balsim's located values.
        sum.listing_values = true;
        sum.range_m = tot.range_x_m;
        sum.apogee_m = tot.apogee_m;
        sum.apogee_time_s = tot.apogee_time_s;
        sum.apogee_from_event = true;
        sum.max_mach = tot.max_mach;
        sum.max_mach_time_s = tot.max_mach_time_s;
        sum.max_qbar_pa = tot.max_qbar_pa;
        sum.max_qbar_time_s = tot.max_qbar_time_s;
        if (tot.rows > 200)  // MAIN 251: IF(IOUT−199) 252,290,290 — the D(60,200) array
          res.warnings.push_back("legacy: " + std::to_string(tot.rows) + " output rows; the 1983 program ends "
                                 "the shot at row 200 (A1.2 item 8: t_max/DELPT + 1 <= 200)");
      } catch (const OutOfModelRange& e) {
        step_failed("legacy", e);
      }
      break;
    }
  }
  res.y_final.assign(res.integration.y_final.begin(), res.integration.y_final.end());
  if (res.integration.status == Status::SolverFailure && !res.y_final.empty()) {
    // No Final record after a failure: the summary describes the last good state.
    FlightPoint fp;
    Branch b;
    b.mode = res.integration.mode_final;
    sys.evaluate(res.integration.t_final, res.y_final, b, fp);
    fill_final(fp, res.integration.t_final);
  }
  if (!sum.apogee_from_event) { sum.apogee_m = max_alt; sum.apogee_time_s = max_alt_t; }
  sum.apogee_above_launch_m = sum.apogee_m - v.launch.altitude_m;
  sum.message = res.integration.message;
  switch (res.integration.status) {
    case Status::TerminalEvent: sum.status = "ok"; break;
    case Status::Ok: sum.status = "time_limit"; break;
    case Status::SolverFailure: sum.status = "solver_failure"; break;
  }
  const std::string& why = res.integration.message;
  const bool ceiling = why == kModelCeilingEvent, floor = why == kModelFloorEvent;
  if (res.integration.status == Status::TerminalEvent && (ceiling || floor)) {
    // The flight reached the end of the atmosphere's range: a distinct status (exit 3).
    sum.status = "model_range";
    sum.message = std::string("the flight left the ") + atmosphere_name(v) + " atmosphere's range at its " +
                  (ceiling ? "ceiling, " : "floor, ") +
                  message_number(ceiling ? sys.atmosphere().flight_ceiling_m() : sys.atmosphere().min_altitude_m()) +
                  " m above sea level, at t = " + message_number(res.integration.t_final, 17) +
                  " s; the trajectory up to there is kept (docs/models/flight-limits.md)";
  } else if (res.integration.status == Status::SolverFailure && is_left_model_range(why)) {
    sum.status = "model_range";  // a fixed step (rk4, the 1983 loop) left a model's range
  } else if (res.integration.status == Status::SolverFailure && why.rfind(kRunLimitMessage, 0) == 0) {
    sum.status = "run_limit";
    sum.message = why + "; the flight is probably diverging (a damping coefficient clp, cmq or cnr of the wrong "
                        "sign?); the trajectory up to there is kept (--step-budget, --event-rows raise the limits)";
  }
}

}  // namespace

FlightResult simulate(const SixDof& sys, const RunOptions& opt, IntegratorSession* session) {
  FlightWorkspace::Impl w;
  w.store.keep = false;  // one flight: no room made for others
  FlightResult res;
  fly(sys, opt, session, w, res);
  return res;
}

void simulate(const SixDof& sys, const RunOptions& opt, IntegratorSession& session, FlightWorkspace& ws,
              FlightResult& out) {
  fly(sys, opt, &session, *ws.impl_, out);
}

}  // namespace balsim
