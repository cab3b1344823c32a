// balsim — private: the RK4 stepping loop behind integrate_rk4 (see rk4_integrator.cpp
// for the documented behaviour).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"
#include "integration_common.hpp"

namespace balsim::detail {

class Rk4Driver {
 public:
  Rk4Driver(const Problem& p, const Rk4Settings& s, const Recorder& rec);
  /// The whole run. An OutOfModelRange from the rhs or an event function ends it with
  /// Status::SolverFailure (Final record at the latest state reached); other exceptions propagate.
  IntegrationResult run();

 private:
  IntegrationResult run_steps();
  /// Something to emit inside a step; `order` breaks ties: 0 sample, 1 state, 2 time event.
  struct Item {
    double t;
    int order;
    std::size_t index;
  };

  /// One step from (t_, y_); returns true when a terminal event ended the run.
  bool step();
  /// RK4 solution at t_ + tau from the step start, projected, into `out`.
  void partial(double tau, Vec out);
  /// Locates event i inside (0, h]; fills tau_[i] and the state block of event i.
  void locate(std::size_t i, double h, double g_lo, double g_hi);
  void eval_g(double t, ConstVec y, std::vector<double>& g);
  void project(Vec y);
  Vec event_state(std::size_t i) { return Vec(y_ev_.data() + i * n_, n_); }
  IntegrationResult finish(Status st, std::string message);

  const Problem& p_;
  const Rk4Settings& s_;
  const OdeSystem& sys_;
  std::size_t n_;
  IntegrationResult res_;
  Emitter out_;
  std::vector<const TimeEvent*> tev_;
  std::size_t ti_ = 0;  ///< first time event not yet processed
  SampleGrid grid_;
  Branch branch_;
  double t_;
  std::vector<double> y_, y_new_, y_part_, scratch_, y_ev_, tau_, g_lo_, g_hi_, g_tmp_;
  std::vector<std::size_t> crossings_, pending_time_;
  std::vector<Item> items_;
  std::string terminal_name_;
  std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
};

}  // namespace balsim::detail
