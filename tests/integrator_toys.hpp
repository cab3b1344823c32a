// balsim tests — toy OdeSystems with closed-form solutions, shared by test_cvode.cpp and
// test_rk4.cpp. Vertical problems use the z-down convention: z is positive downwards,
// altitude = −z, gravity accelerates vz positively.
#pragma once

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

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

inline long count_kind(const std::vector<Captured>& v, balsim::RecordKind k) {
  long n = 0;
  for (const auto& c : v) n += c.kind == k;
  return n;
}

}  // namespace toys
