// balsim — the 1983 main loop (documented in include/balsim/legacy/legacy_loop.hpp and
// docs/legacy.md). Line numbers ~N refer to the plain-text transcription of DRES SM 1081.
#include "balsim/legacy/legacy_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/legacy/legacy_pass.hpp"
#include "../integrators/integration_common.hpp"

namespace balsim {

namespace {

constexpr double kFt = 0.3048;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLocateTol = 1e-12;  ///< bracket width for the interpolated end [s]
constexpr int kIllinoisIterations = 30, kMaxLocateIterations = 200;

/// What one pass leaves behind: the listing's state variables X, their derivatives XD, the
/// block's variables and the flags carried from pass to pass.
struct PassState {
  double time = 0.0;
  std::vector<double> y, ydot;
  FrozenBlock blk;
  FlightPoint fp;
  int mode = 0;        ///< LaunchMode of the last pass: Sliding under statement 202, else Free
  bool first = true;   ///< IPASS = 0 (never reset: only the first pass of the run)
  bool on_rail = false;
  std::array<bool, kMaxStages> on{};

  /// `*this = c` without the flight point but its height, the one member of a previous step's
  /// flight point the loop reads (height_g); a trial step from it evaluates its own (pass()).
  /// Without `trial` only what the apogee event and height_g read: time, y, mode, height (the
  /// rest, ~0.7 kB with the block, is read only by locate_end's trial steps).
  void keep(const PassState& c, bool trial) {
    time = c.time;
    y.assign(c.y.begin(), c.y.end());
    fp.height_m = c.fp.height_m;
    mode = c.mode;
    if (!trial) return;
    ydot.assign(c.ydot.begin(), c.ydot.end());
    blk = c.blk;
    first = c.first;
    on_rail = c.on_rail;
    on = c.on;
  }
};

struct Pending {
  double t;
  std::vector<double> y;
  int mode;
  std::string name;
};

// RUNK1's stages on distinct arrays (restrict: no aliasing, so the compiler may pair the
// element operations in vector registers — each element's arithmetic is the same).
/// KUTTA = 1, 2: K = XD·DT, X = SX + 0.5·K.
void rk_half(std::size_t n, const double* __restrict yd, double h, const double* __restrict sx,
             double* __restrict k, double* __restrict y) {
  for (std::size_t i = 0; i < n; ++i) {
    k[i] = yd[i] * h;
    y[i] = sx[i] + 0.5 * k[i];
  }
}
/// KUTTA = 3: C3 = XD·DT, X = SX + C3.
void rk_full(std::size_t n, const double* __restrict yd, double h, const double* __restrict sx,
             double* __restrict k, double* __restrict y) {
  for (std::size_t i = 0; i < n; ++i) {
    k[i] = yd[i] * h;
    y[i] = sx[i] + k[i];
  }
}
/// KUTTA = 4: C4 = XD·DT, X = SX + (C1 + C4 + 2·(C2 + C3))/6.
void rk_last(std::size_t n, const double* __restrict yd, double h, const double* __restrict sx,
             const double* __restrict c1, const double* __restrict c2, const double* __restrict c3,
             double* __restrict c4, double* __restrict y) {
  for (std::size_t i = 0; i < n; ++i) {
    c4[i] = yd[i] * h;
    y[i] = sx[i] + (c1[i] + c4[i] + 2. * (c2[i] + c3[i])) / 6.;
  }
}

void check_step(double v, const char* key) {
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(key, "must be a finite time > 0 s");
}

class LegacyLoop {
 public:
  LegacyLoop(const SixDof& sys, const LegacySettings& s, const Recorder& rec)
      : sys_(sys), S_(sys.layout()), s_(s), v_(sys.vehicle()), out_(rec, res_.events) {
    dt_burn_ = s.dt_burn > 0.0 ? s.dt_burn : v_.sim.dt_burn_s;
    dt_coast_ = s.dt_coast > 0.0 ? s.dt_coast : v_.sim.dt_coast_s;
    delpt_ = s.output_dt > 0.0 ? s.output_dt : v_.sim.sample_dt_s;
    check_step(dt_burn_, "legacy.dt_burn (DEL2)");
    check_step(dt_coast_, "legacy.dt_coast (DEL1)");
    check_step(delpt_, "legacy.output_dt (DELPT)");
    classic_ = s.stages == LegacySettings::Stages::Classic;
    wrap_phi_ = v_.listing.wrap_phi && S_.attitude == AttitudeRep::Euler;
    aligned_ = classic_ && s.align;
    interpolated_ = s.end == LegacySettings::End::Interpolated;
    if (aligned_) disc_ = sys.propulsion().discontinuity_times();
    const std::size_t n = S_.size;
    sx_.resize(n); c1_.resize(n); c2_.resize(n); c3_.resize(n); c4_.resize(n); scratch_.resize(n);
  }

  IntegrationResult run(LegacyTotals* totals);

 private:
  void pass(PassState& c, bool block_pass, double tb, bool events);
  void step(PassState& c, double h, double t_full, double tb, bool events);
  /// Full-step bookkeeping (labels 5–252); returns true when the shot ends.
  bool full_step(PassState& c, bool first, double h, double tb);
  void locate_end(PassState& c, double h, double tb);
  void flush() {
    std::stable_sort(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) { return a.t < b.t; });
    for (const Pending& p : pending_) out_.event(p.name, p.t, p.y, p.mode);
    pending_.clear();
  }
  /// Listing switch multi_motor_simplifications: a row prints the block's mass properties,
  /// thrust and flows (OUTPU prints XIX … of the last block pass, whose FSMOT was carried from
  /// the pass before); otherwise null, the row is evaluated at (t, y).
  const SuppliedTerms* row_terms(const PassState& c) {
    if (!v_.listing.multi_motor_simplifications) return nullptr;
    held_ = SuppliedTerms{&c.blk.mass, &c.blk.thrust, &c.blk.flow_kgps, c.blk.thrust.plume_drag,
                          c.blk.thrust.plume_normal, c.blk.thrust.plume_cp};
    return &held_;
  }
  /// Height above the launch point less ALTST, from the Earth model (flat: −ZI − ALTST).
  double height_g(const PassState& c) const { return c.fp.height_m - v_.sim.alt_stop_m; }

  const SixDof& sys_;
  const StateLayout& S_;
  const LegacySettings& s_;
  const Vehicle& v_;
  IntegrationResult res_;
  detail::Emitter out_;
  double dt_burn_, dt_coast_, delpt_;
  bool classic_, aligned_, interpolated_, wrap_phi_;
  std::vector<double> disc_;
  std::size_t di_ = 0;
  std::vector<double> sx_, c1_, c2_, c3_, c4_, scratch_;
  std::vector<Pending> pending_;
  SuppliedTerms held_;         ///< row_terms()
  PassState prev_;             ///< the previous full step (PassState::keep: of its fp only height_m)
  LegacyTotals tot_;
  double delt_ = 0.0, ptime_ = 0.0;
  bool last_was_max_ = false;
  bool ended_by_altitude_ = false;
};

// One derivative evaluation ("pass KUTTA": labels 4 … 230) at (c.time, c.y).
void LegacyLoop::pass(PassState& c, bool block_pass, double tb, bool events) {
  // Label 4: PHI = AMOD(PHI, 6.28318531) on every pass (listing switch wrap_phi; Euler angles).
  if (wrap_phi_) c.y[S_.att] = std::fmod(c.y[S_.att], 6.28318531);
  if (block_pass) {  // GOTO (390,300,390,300), KUTTA → 300 on the passes after KUTTA = 2, 4
    legacy_block(sys_, c.time, c.y, tb, c.blk);  // keeps c.blk's mass properties when their inputs repeat
    for (std::size_t i = 0; i < S_.n_stages; ++i) {  // c.on = c.blk.on (beyond n_stages both stay false)
      if (events && c.blk.on[i] != c.on[i])
        pending_.push_back({c.time, c.y, c.mode, (c.blk.on[i] ? "ignition:" : "burnout:") + v_.stages[i].name});
      c.on[i] = c.blk.on[i];  // per element: a wide load of the block's just-stored flags stalls
    }
  }
  const Vec3 r(c.y[S_.r_I], c.y[S_.r_I + 1], c.y[S_.r_I + 2]);
  // IF(S−SGUID) 202,202,230 (seed 1834): also true at s = 0 with SGUID = 0.
  const bool rail = rail_distance(v_.launch, r) <= v_.launch.rail_length_m;
  Branch b;
  b.t = tb;
  b.mode = static_cast<int>(rail ? LaunchMode::Sliding : LaunchMode::Free);
  // The loop reads height, climb rate, q̄ and Mach of a pass; rows are evaluated by the recorder.
  const LegacyPass lp{&c.blk, c.first, block_pass || s_.plume_drag_every_pass, /*outputs=*/false};
  evaluate_pass(sys_, c.time, c.y, b, c.fp, c.ydot, lp);  // Sliding: PD = QD = RD = VD = WD = 0
  c.first = false;
  ++tot_.passes;
  if (rail) {  // 202: UD = AMAX1(UD, 0.), V = VO, W = WO; P is not reset
    c.ydot[S_.v_B] = std::max(c.ydot[S_.v_B], 0.0);
    c.y[S_.v_B + 1] = v_.launch.v0_mps;  // overwritten by RUNK1 except after pass 4
    c.y[S_.v_B + 2] = v_.launch.w0_mps;
  } else if (events && c.on_rail && v_.launch.rail_length_m > 0.0) {
    pending_.push_back({c.time, c.y, static_cast<int>(LaunchMode::Free), "rail_exit"});
  }
  c.on_rail = rail;
  c.mode = b.mode;
}

// Labels 1–3 with RUNK1 (seed ~2295): one step of length h from (c.time, c.y), whose slope
// c.ydot is the last pass's. Listing: TIME += h/2 before stages 2 and 4; Classic: before 1 and 3.
void LegacyLoop::step(PassState& c, double h, double t_full, double tb, bool events) {
  const std::size_t n = S_.size;
  const double t0 = c.time;
  const double t_mid = t0 + h * 0.5;  // TIME = TIME + DELT*0.5
  if (std::isnan(t_full)) t_full = t_mid + h * 0.5;
  std::copy(c.y.begin(), c.y.end(), sx_.begin());    // KUTTA = 1: SX = X, C1 = XD·DT, X = SX + 0.5·C1
  rk_half(n, c.ydot.data(), h, sx_.data(), c1_.data(), c.y.data());
  c.time = classic_ ? t_mid : t0;
  pass(c, classic_, tb, events);  // k2 — listing: at t_n with the block of t_n
  c.time = t_mid;                 // label 2 (KUTTA = 2)
  rk_half(n, c.ydot.data(), h, sx_.data(), c2_.data(), c.y.data());
  pass(c, true, tb, events);      // k3 — block at t_n + h/2, propellant of y_n + k2/2
  c.time = classic_ ? t_full : t_mid;
  rk_full(n, c.ydot.data(), h, sx_.data(), c3_.data(), c.y.data());
  pass(c, classic_, tb, events);  // k4 — listing: at t_n + h/2 with the block of k3
  c.time = t_full;                // label 2 (KUTTA = 4)
  rk_last(n, c.ydot.data(), h, sx_.data(), c1_.data(), c2_.data(), c3_.data(), c4_.data(), c.y.data());
  // The listing integrates Euler angles; a quaternion state is normalised as the RK4 driver does
  // (SixDof::project leaves Euler angles alone: their projection is 0, nothing to measure).
  if (S_.attitude == AttitudeRep::Quaternion)
    res_.stats.max_projection = std::max(res_.stats.max_projection, detail::project_measured(sys_, c.y, scratch_));
  pass(c, true, tb, events);      // next k1 — block at t_n + h
  ++res_.stats.steps;
}

// Interpolated end: the height crossing inside the last step, by Illinois regula falsi on
// τ ↦ g(step of length τ from the previous full step), as the RK4 driver locates events.
void LegacyLoop::locate_end(PassState& c, double h, double tb) {
  double a = 0.0, fa = height_g(prev_), b = h, fb = height_g(c);
  int side = 0;
  for (int it = 0; it < kMaxLocateIterations && b - a > kLocateTol; ++it) {
    double m = it < kIllinoisIterations ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if (!(m > a && m < b)) m = 0.5 * (a + b);
    PassState trial = prev_;
    step(trial, m, prev_.time + m, tb, false);
    --res_.stats.steps;
    const double fm = height_g(trial);
    if (fm <= 0.0) {
      b = m; fb = fm; c = std::move(trial);
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = m; fa = fm;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
}

bool LegacyLoop::full_step(PassState& c, bool first, double h, double tb) {
  // 255–259: maxima at full steps only. ALT = −ZI + ALTO (above sea level); APOGE starts at 0.
  const double alt = c.fp.altitude_m;
  auto sample_maxima = [&](const PassState& p) {
    if (p.fp.aero.qbar > tot_.max_qbar_pa) { tot_.max_qbar_pa = p.fp.aero.qbar; tot_.max_qbar_time_s = p.time; }
    if (p.fp.aero.mach > tot_.max_mach) { tot_.max_mach = p.fp.aero.mach; tot_.max_mach_time_s = p.time; }
  };
  sample_maxima(c);
  if (alt > tot_.apogee_m) {
    tot_.apogee_m = alt;
    tot_.apogee_time_s = c.time;
    last_was_max_ = true;
  } else if (last_was_max_) {  // the previous full step was the (new) largest ALT: TAPOG
    pending_.push_back({prev_.time, prev_.y, prev_.mode, "apogee"});
    last_was_max_ = false;
  }
  // 231–233: DELT from LOMO of this pass (aligned: the motor state on the next step).
  const bool on = aligned_ ? sys_.propulsion().burning(c.time) : c.blk.motor_on;
  delt_ = on ? dt_burn_ : dt_coast_;

  // 240–241: end of shot. Listing: descending and −ZI − ALTST − ZDI·DELT/2 ≤ 0, or
  // TIME − TSTOP + DELT/2 ≥ 0. Interpolated: a located crossing, or TIME = TSTOP.
  bool end_alt = false, end_time = false;
  if (!interpolated_) {
    const double zdi = -c.fp.hdot_mps;  // rate of descent (flat: ZDI = ż_I)
    if (zdi > 0.0 && c.fp.height_m - v_.sim.alt_stop_m - zdi * delt_ * 0.5 <= 0.0) end_alt = true;
    else if (c.time - v_.sim.t_stop_s + delt_ * 0.5 >= 0.0) end_time = true;
  } else if (!first && height_g(prev_) > 0.0 && height_g(c) <= 0.0) {
    locate_end(c, h, tb);
    const double t_end = c.time;  // events of the part of the step after the crossing are dropped
    std::erase_if(pending_, [t_end](const Pending& p) { return p.t > t_end; });
    sample_maxima(c);  // the located end is a flight point like the full steps
    end_alt = true;
  } else if (c.time >= v_.sim.t_stop_s - 1e-9 * delt_) {
    end_time = true;
  }
  // 250–251: output when TIME ≥ PTIME − 0.001·DELT, then PTIME = PTIME + DELPT. At t = 0 the
  // test always passes; that row is recorded before the events at t = 0 (e.g. an ignition).
  const bool output = c.time - ptime_ + .001 * delt_ >= 0.0;
  if (first) {
    out_.record(RecordKind::Initial, c.time, c.y, c.mode, row_terms(c));
    ptime_ = ptime_ + delpt_;
    ++tot_.rows;
  }
  flush();
  if (end_alt || end_time) {  // 290: KILL = 1, one more row, then 299
    ++tot_.rows;
    if (end_alt) out_.event("termination", c.time, c.y, c.mode);
    ended_by_altitude_ = end_alt;
    out_.record(RecordKind::Final, c.time, c.y, c.mode, row_terms(c));
    return true;
  }
  if (output && !first) {
    out_.record(RecordKind::Sample, c.time, c.y, c.mode, row_terms(c));
    ptime_ = ptime_ + delpt_;
    ++tot_.rows;
  }
  return false;
}

IntegrationResult LegacyLoop::run(LegacyTotals* totals) {
  const auto wall0 = std::chrono::steady_clock::now();
  PassState c;
  c.y = sys_.initial_state();
  if (s_.u0_offset) c.y[S_.v_B] += 0.0001 * kFt;  // U = UO + 0.0001 (ft/s)
  c.ydot.assign(S_.size, 0.0);
  delt_ = dt_coast_;  // DELT = DEL1 (printed "DELE", seed 1336)
  double tb = kNaN;  // aligned: k1 is evaluated again on each step's branch below
  pass(c, true, tb, true);  // KUTTA = 4, GOTO 4: the first pass, with the block, at t = 0
  bool first = true;
  double h = 0.0;
  // The state after the last completed full step: what a failure ends on.
  double good_t = c.time;
  std::vector<double> good_y;
  int good_mode = c.mode;
  try {
    while (!full_step(c, first, h, tb)) {
      good_t = c.time;
      good_y.assign(c.y.begin(), c.y.end());
      good_mode = c.mode;
      first = false;
      double t_full = kNaN;
      h = delt_;
      if (aligned_) {  // end on the next discontinuity; slack as the RK4 driver's
        const double slack = 1e-6 * delt_;
        while (di_ < disc_.size() && disc_[di_] <= c.time + slack) ++di_;
        t_full = c.time + delt_;
        if (di_ < disc_.size() && t_full > disc_[di_] - slack) t_full = disc_[di_];
      }
      const double t_next = std::isnan(t_full) ? c.time + h : t_full;
      if (interpolated_ && t_next > v_.sim.t_stop_s - 1e-6 * delt_) t_full = v_.sim.t_stop_s;  // end on TSTOP
      if (!std::isnan(t_full)) h = t_full - c.time;
      if (aligned_) {  // classic RK4 one-sided: k1 again, on the new step's branch
        tb = 0.5 * (c.time + t_full);
        pass(c, true, tb, true);
      }
      prev_.keep(c, interpolated_);
      step(c, h, t_full, tb, true);
    }
    res_.status = ended_by_altitude_ ? Status::TerminalEvent : Status::Ok;
    res_.message = res_.status == Status::TerminalEvent ? "termination" : "";
  } catch (const OutOfModelRange& e) {
    // A fixed step cannot be retried smaller: the shot ends on the last completed full step,
    // keeping every row and counter computed so far (as a CVODE failure does).
    if (good_y.empty()) throw;  // the very first step: nothing was completed
    c.time = good_t;
    c.y = good_y;
    c.mode = good_mode;
    out_.record(RecordKind::Final, c.time, c.y, c.mode);
    res_.status = Status::SolverFailure;
    res_.message = step_left_model_range("legacy", good_t, e.what());
  }
  res_.t_final = c.time;
  res_.y_final = c.y;
  res_.mode_final = c.mode;
  res_.stats.rhs_evals = tot_.passes;
  res_.stats.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  tot_.steps = res_.stats.steps;
  tot_.range_x_m = c.y[S_.r_I];
  tot_.flight_time_s = c.time;
  if (totals != nullptr) *totals = tot_;
  return std::move(res_);
}

}  // namespace

IntegrationResult integrate_legacy(const SixDof& sys, const LegacySettings& s, const Recorder& rec,
                                   LegacyTotals* totals) {
  LegacyLoop loop(sys, s, rec);
  return loop.run(totals);
}

}  // namespace balsim
