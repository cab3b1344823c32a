// balsim tests — toy OdeSystems with closed-form solutions, shared by test_cvode.cpp and
// test_rk4.cpp. Vertical problems use the z-down convention: z is positive downwards,
// altitude = −z, gravity accelerates vz positively.
#pragma once

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>
#include <utility>

#include "balsim/integrators/ode_system.hpp"

// Printable enums for Boost.Test messages.
namespace balsim {
inline std::ostream& operator<<(std::ostream& os, Status s) {
  return os << (s == Status::Ok ? "Ok" : s == Status::TerminalEvent ? "TerminalEvent" : "SolverFailure");
}
inline std::ostream& operator<<(std::ostream& os, RecordKind k) {
  const char* names[] = {"Initial", "Sample", "Event", "Final"};
  return os << names[static_cast<int>(k)];
}
}  // namespace balsim

namespace toys {

using balsim::Branch;
using balsim::ConstVec;
using balsim::Vec;

constexpr double kG = 9.80665;  // [m/s²]

/// y' = −k·y.
struct Decay final : balsim::OdeSystem {
  double k = 1.0;
  std::size_t size() const override { return 1; }
  void rhs(double, ConstVec y, Vec d, const Branch&) const override { d[0] = -k * y[0]; }
};

/// x' = v, v' = −ω²x.
struct Oscillator final : balsim::OdeSystem {
  double w = 1.0;
  std::size_t size() const override { return 2; }
  void rhs(double, ConstVec y, Vec d, const Branch&) const override {
    d[0] = y[1];
    d[1] = -w * w * y[0];
  }
};

/// State (z, vz), z down. Full gravity, except half gravity (a "parachute") in mode
/// `half_gravity_mode`.
struct Projectile final : balsim::OdeSystem {
  int half_gravity_mode = 1;
  std::size_t size() const override { return 2; }
  void rhs(double, ConstVec y, Vec d, const Branch& b) const override {
    d[0] = y[1];
    d[1] = b.mode == half_gravity_mode ? 0.5 * kG : kG;
  }
};

/// x'' = a while Branch::select(t) < t_switch, 0 after. Counts evaluations whose branch
/// time lies on the other side of t_switch than t itself (t == t_switch may use either):
/// the counter is a test probe, not state the dynamics depend on.
struct PiecewiseForcing final : balsim::OdeSystem {
  double a = 3.0, t_switch = 1.0;
  long* wrong_branch = nullptr;
  std::size_t size() const override { return 2; }
  void rhs(double t, ConstVec y, Vec d, const Branch& b) const override {
    const double tb = b.select(t);
    if (wrong_branch && ((t < t_switch && tb > t_switch) || (t > t_switch && tb < t_switch)))
      ++*wrong_branch;
    d[0] = y[1];
    d[1] = tb < t_switch ? a : 0.0;
  }
};

/// x' = −x + u, u = 1 while Branch::select(t) < t_switch, 0 after; x(0) = 0:
/// x = 1 − e^{−t} before, x(t_s)·e^{−(t − t_s)} after.
struct SwitchedRelaxation final : balsim::OdeSystem {
  double t_switch = 1.0;
  std::size_t size() const override { return 1; }
  void rhs(double t, ConstVec y, Vec d, const Branch& b) const override {
    d[0] = -y[0] + (b.select(t) < t_switch ? 1.0 : 0.0);
  }
  double exact(double t) const {
    if (t <= t_switch) return 1.0 - std::exp(-t);
    return (1.0 - std::exp(-t_switch)) * std::exp(-(t - t_switch));
  }
};

/// A rocket on a launcher (z down): held (vz' = 0) before ignition at t_ign, net upward
/// acceleration A − g while burning until t_bo, then ballistic.
struct LauncherRocket final : balsim::OdeSystem {
  double t_ign = 1.0, t_bo = 2.0, A = 30.0;
  std::size_t size() const override { return 2; }
  void rhs(double t, ConstVec y, Vec d, const Branch& b) const override {
    const double tb = b.select(t);
    d[0] = y[1];
    d[1] = tb < t_ign ? 0.0 : (tb < t_bo ? kG - A : kG);
  }
  double apogee_time() const { return t_bo + (A - kG) * (t_bo - t_ign) / kG; }
};

/// Stiff: y1' = −λ(y1 − cos t) − sin t → y1 = cos t + (y1(0) − 1)e^{−λt}; y2' = −y2.
struct StiffLinear final : balsim::OdeSystem {
  double lambda = 1e4;
  std::size_t size() const override { return 2; }
  void rhs(double t, ConstVec y, Vec d, const Branch&) const override {
    d[0] = -lambda * (y[0] - std::cos(t)) - std::sin(t);
    d[1] = -y[1];
  }
};

/// Uniform rotation of (x, y); project() normalises to the unit circle.
struct UnitRotation final : balsim::OdeSystem {
  double w = 1.0;
  std::size_t size() const override { return 2; }
  void rhs(double, ConstVec y, Vec d, const Branch&) const override {
    d[0] = -w * y[1];
    d[1] = w * y[0];
  }
  void project(Vec y) const override {
    const double r = std::hypot(y[0], y[1]);
    y[0] /= r;
    y[1] /= r;
  }
};

struct ToyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// y' = −y, throws ToyError once t > t_throw; counts the calls made after the first
/// throw (a test probe: an integrator must stop calling a system that threw).
struct ThrowingDecay final : balsim::OdeSystem {
  double t_throw = 0.5;
  long* throws = nullptr;
  std::size_t size() const override { return 1; }
  void rhs(double t, ConstVec y, Vec d, const Branch&) const override {
    if (t > t_throw) {
      if (throws) ++*throws;
      throw ToyError("rhs refused");
    }
    d[0] = -y[0];
  }
};

/// Everything a Recorder saw, copied.
struct Captured {
  balsim::RecordKind kind;
  double t;
  std::vector<double> y;
  int mode;
  std::string name;
};

inline balsim::Recorder capture(std::vector<Captured>& out) {
  return [&out](const balsim::Record& r) {
    out.push_back({r.kind, r.t, std::vector<double>(r.y.begin(), r.y.end()), r.mode,
                   r.event_name ? *r.event_name : std::string()});
  };
}

// ---- Problems shared by the CVODE and RK4 tests (the same scenario, each integrator's checks) ----

/// A problem on `sys` from y0 at t = 0 to t_end, no events.
inline balsim::Problem make(const balsim::OdeSystem& sys, std::vector<double> y0, double t_end) {
  balsim::Problem p;
  p.system = &sys;
  p.y0 = std::move(y0);
  p.t_end = t_end;
  return p;
}

/// Thrown up at v0 from z = 0 (z down): "apogee" when vz rises through 0 (at v0/g), terminal
/// "impact" when the altitude −z falls through 0 (at 2·v0/g; its g is exactly 0 at t0 and must
/// not fire there).
inline balsim::Problem projectile_events(const Projectile& sys, double v0) {
  balsim::Problem p = make(sys, {0.0, -v0}, 100.0);
  p.state_events.push_back({"apogee", balsim::Direction::Rising,
                            [](double, ConstVec y, const Branch&) { return y[1]; }, false, {}});
  p.state_events.push_back({"impact", balsim::Direction::Falling,
                            [](double, ConstVec y, const Branch&) { return -y[0]; }, true, {}});
  return p;
}

/// Thrown up at v0 from z = 0; at apogee (vz rising through 0) the handler switches `sys` to
/// half gravity (mode 1); "impact" (z back to 0) is terminal. The fall from H = v0²/2g then takes
/// sqrt(2H/(g/2)) = √2·v0/g: impact at (1 + √2)·v0/g.
inline balsim::Problem apogee_switch(const Projectile& sys, double v0) {
  balsim::Problem p = make(sys, {0.0, -v0}, 100.0);
  p.state_events.push_back({"apogee", balsim::Direction::Rising,
                            [](double, ConstVec y, const Branch&) { return y[1]; }, false,
                            [](double, Vec, int& mode) { mode = 1; }});
  p.state_events.push_back({"impact", balsim::Direction::Falling,
                            [](double, ConstVec y, const Branch&) { return -y[0]; }, true, {}});
  return p;
}
inline double apogee_switch_impact_time(double v0) { return (1.0 + std::sqrt(2.0)) * v0 / kG; }

/// Dropped from h0 until t_end; each "bounce" (z falling through 0) reverses vz scaled by e and
/// counts in the mode (set sys.half_gravity_mode = −1 so that gravity stays full).
inline balsim::Problem bouncing_ball(const Projectile& sys, double h0, double e, double t_end) {
  balsim::Problem p = make(sys, {-h0, 0.0}, t_end);
  p.state_events.push_back({"bounce", balsim::Direction::Falling,
                            [](double, ConstVec y, const Branch&) { return -y[0]; }, false,
                            [e](double, Vec y, int& mode) { y[1] = -e * y[1]; ++mode; }});
  return p;
}
/// The bounce times before t_end: t1 = sqrt(2h0/g), t_{k+1} = t_k + 2·e^k·v1/g, v1 = g·t1.
inline std::vector<double> bounce_times(double h0, double e, double t_end) {
  const double t1 = std::sqrt(2 * h0 / kG), v1 = kG * t1;
  std::vector<double> t{t1};
  for (int k = 1; t.back() + 2 * std::pow(e, k) * v1 / kG < t_end; ++k) t.push_back(t.back() + 2 * std::pow(e, k) * v1 / kG);
  return t;
}

/// Decay on [0, 3] with "step" (g jumps from −1 to exactly 0 at t = 1 and stays 0; its handler
/// counts into `handled`) and "never" (g ≡ 0: must never fire).
inline balsim::Problem step_and_zero_events(const Decay& sys, int& handled) {
  balsim::Problem p = make(sys, {1.0}, 3.0);
  p.state_events.push_back({"step", balsim::Direction::Rising,
                            [](double t, ConstVec, const Branch&) { return t < 1.0 ? -1.0 : 0.0; }, false,
                            [&handled](double, Vec, int&) { ++handled; }});
  p.state_events.push_back({"never", balsim::Direction::Either,
                            [](double, ConstVec, const Branch&) { return 0.0; }, false, {}});
  return p;
}

/// The launcher rocket to t = 20 with "ignition"/"burnout" time events, "apogee" (vz rising
/// through 0: fires once) and "drop" (vz falling through 0: exactly 0 until ignition, strictly
/// negative after, so by the zero-start rule it fires once, at ignition).
inline balsim::Problem launcher_events(const LauncherRocket& sys) {
  balsim::Problem p = make(sys, {0.0, 0.0}, 20.0);
  p.time_events.push_back({sys.t_ign, "ignition", false, {}});
  p.time_events.push_back({sys.t_bo, "burnout", false, {}});
  p.state_events.push_back({"apogee", balsim::Direction::Rising,
                            [](double, ConstVec y, const Branch&) { return y[1]; }, false, {}});
  p.state_events.push_back({"drop", balsim::Direction::Falling,
                            [](double, ConstVec y, const Branch&) { return y[1]; }, false, {}});
  return p;
}

inline long count_kind(const std::vector<Captured>& v, balsim::RecordKind k) {
  long n = 0;
  for (const auto& c : v) n += c.kind == k;
  return n;
}

}  // namespace toys
