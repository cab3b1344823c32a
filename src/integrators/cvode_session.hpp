// balsim — private: the Session that owns every CVODE object of one run (callbacks in
// sundials_callbacks.hpp). Included only by cvode_integrator.cpp (the CVODE Stepper).
#pragma once

#include <algorithm>
#include <exception>
#include <string>
#include <vector>

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "balsim/error.hpp"
#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"
#include "fast_nvector.hpp"
#include "integration_common.hpp"
#include "sundials_callbacks.hpp"
#include "sundials_handles.hpp"

namespace balsim::detail {

inline void validate_settings(const CvodeSettings& s) {
  const bool bdf = s.method == CvodeSettings::Method::Bdf;
  if (!(s.rtol > 0.0)) throw InputError("cvode.rtol", "must be > 0");
  if (!(s.atol >= 0.0)) throw InputError("cvode.atol", "must be >= 0");
  if (s.max_steps <= 0) throw InputError("cvode.max_steps", "must be > 0");
  if (!(s.h_init >= 0.0)) throw InputError("cvode.h_init", "must be >= 0 (0 = automatic)");
  if (!(s.h_max >= 0.0)) throw InputError("cvode.h_max", "must be >= 0 (0 = unlimited)");
  if (s.max_order < 0 || s.max_order > (bdf ? 5 : 12))
    throw InputError("cvode.max_order", bdf ? "must be in 0..5 for BDF" : "must be in 0..12 for Adams");
  validate_atol_groups(s.atol_groups, "cvode");
}

/// Owns every SUNDIALS object of one run — or of many runs of one size and event count in turn
/// (restart(): CVodeReInit on the same objects, nothing created). Members are destroyed in
/// reverse order, so the CVODE memory goes first and the context last.
class Session {
 public:
  Session(const CvodeSettings& s, CallbackData& cb, double t0, ConstVec y0, int n_roots)
      : n_(static_cast<sunindextype>(y0.size())) {
    SUNContext raw_ctx = nullptr;
    check(SUNContext_Create(nullptr, &raw_ctx), "SUNContext_Create", t0);
    ctx_.reset(raw_ctx);
    y_.reset(require(N_VNew_Serial(n_, ctx_.get()), "N_VNew_Serial", t0));
    // Before CVodeInit: every vector CVODE and the nonlinear solver clone from y inherit it.
    if (!s.stock_vector_kernels) use_fast_serial_kernels(y_.get());
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_.get()));
    dense_.reset(require(N_VClone(y_.get()), "N_VClone", t0));  // samples (CVodeGetDky)
    const bool bdf = s.method == CvodeSettings::Method::Bdf;
    mem_.reset(require(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx_.get()), "CVodeCreate", t0));
    void* m = mem_.get();
    check(CVodeSetErrHandlerFn(m, sundials_error_handler, &cb), "CVodeSetErrHandlerFn", t0);
    check(CVodeInit(m, sundials_rhs, t0, y_.get()), "CVodeInit", t0, cb.message);
    set_tolerances(s, cb, t0);
    check(CVodeSetUserData(m, &cb), "CVodeSetUserData", t0);
    check(CVodeSetMaxNumSteps(m, s.max_steps), "CVodeSetMaxNumSteps", t0, cb.message);
    if (s.h_init > 0.0) check(CVodeSetInitStep(m, s.h_init), "CVodeSetInitStep", t0);
    if (s.h_max > 0.0) check(CVodeSetMaxStep(m, s.h_max), "CVodeSetMaxStep", t0, cb.message);
    if (s.max_order > 0) check(CVodeSetMaxOrd(m, s.max_order), "CVodeSetMaxOrd", t0, cb.message);
    if (bdf) {
      A_.reset(require(SUNDenseMatrix(n_, n_, ctx_.get()), "SUNDenseMatrix", t0));
      ls_.reset(require(SUNLinSol_Dense(y_.get(), A_.get(), ctx_.get()), "SUNLinSol_Dense", t0));
      check(CVodeSetLinearSolver(m, ls_.get(), A_.get()), "CVodeSetLinearSolver", t0, cb.message,
            FlagFamily::LinearSolver);
    } else {
      nls_.reset(require(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get()),
                                 "SUNNonlinSol_FixedPoint", t0));
      check(CVodeSetNonlinearSolver(m, nls_.get()), "CVodeSetNonlinearSolver", t0, cb.message);
    }
    n_roots_ = n_roots;
    if (n_roots > 0) {
      check(CVodeRootInit(m, n_roots, sundials_roots), "CVodeRootInit", t0, cb.message);
      set_root_directions(cb, t0);
      check(CVodeSetNoInactiveRootWarn(m), "CVodeSetNoInactiveRootWarn", t0);
    }
  }
  /// Can restart() serve a run of this size and event count?
  bool fits(std::size_t n, int n_roots) const noexcept {
    return static_cast<sunindextype>(n) == n_ && n_roots == n_roots_;
  }
  /// A new run on the same objects (same settings): y ← y0, CVodeReInit at t0, the problem's
  /// tolerances and event directions, the first step's h_init again. No SUNDIALS object is
  /// created (CVodeSVtolerances reuses its vector after the first time).
  void restart(const CvodeSettings& s, CallbackData& cb, double t0, ConstVec y0) {
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_.get()));
    void* m = mem_.get();
    check(CVodeReInit(m, t0, y_.get()), "CVodeReInit", t0, cb.message);
    set_tolerances(s, cb, t0);
    check(CVodeSetInitStep(m, s.h_init), "CVodeSetInitStep", t0);
    if (n_roots_ > 0) set_root_directions(cb, t0);
  }
  void* mem() const noexcept { return mem_.get(); }
  N_Vector y() const noexcept { return y_.get(); }
  N_Vector dense() const noexcept { return dense_.get(); }
  Vec state() const noexcept { return Vec(N_VGetArrayPointer(y_.get()), static_cast<std::size_t>(n_)); }

  /// Adds CVODE's counters to `st` (the root-function calls are counted in the callback,
  /// CallbackData::g_calls). CVodeReInit zeroes the integrator's counters, but the
  /// linear solver's are zeroed only by the next CVode call; so nothing is added unless
  /// CVode has evaluated the rhs since the last (re)initialisation (no double counting
  /// when two restarts follow each other at one time).
  void harvest(SolverStats& st, bool bdf) const {
    long v = 0;
    void* m = mem_.get();
    if (CVodeGetNumRhsEvals(m, &v) != CV_SUCCESS || v == 0) return;
    st.rhs_evals += v;
    if (CVodeGetNumSteps(m, &v) == CV_SUCCESS) st.steps += v;
    if (bdf && CVodeGetNumLinRhsEvals(m, &v) == CVLS_SUCCESS) st.rhs_evals += v;
    if (CVodeGetNumErrTestFails(m, &v) == CV_SUCCESS) st.error_test_failures += v;
    if (CVodeGetNumNonlinSolvIters(m, &v) == CV_SUCCESS) st.nonlinear_iterations += v;
    if (CVodeGetNumNonlinSolvConvFails(m, &v) == CV_SUCCESS) st.nonlinear_convergence_failures += v;
  }

 private:
  void set_tolerances(const CvodeSettings& s, CallbackData& cb, double t0) {
    absolute_tolerance(*cb.problem, s.atol, s.atol_groups, atol_);
    void* m = mem_.get();
    if (atol_.per_component.empty()) {
      check(CVodeSStolerances(m, s.rtol, atol_.uniform), "CVodeSStolerances", t0, cb.message);
      return;
    }
    if (!atol_vec_) atol_vec_.reset(require(N_VClone(y_.get()), "N_VClone", t0));
    std::copy(atol_.per_component.begin(), atol_.per_component.end(), N_VGetArrayPointer(atol_vec_.get()));
    check(CVodeSVtolerances(m, s.rtol, atol_vec_.get()), "CVodeSVtolerances", t0, cb.message);
  }
  void set_root_directions(CallbackData& cb, double t0) {
    dir_.clear();
    for (const auto& e : cb.problem->state_events) dir_.push_back(static_cast<int>(e.direction));
    check(CVodeSetRootDirection(mem_.get(), dir_.data()), "CVodeSetRootDirection", t0, cb.message);
  }

  sunindextype n_;
  int n_roots_ = 0;
  AbsTolerance atol_;
  std::vector<int> dir_;
  ContextOwner ctx_;
  VectorOwner y_;
  VectorOwner dense_;
  VectorOwner atol_vec_;
  MatrixOwner A_;
  LinearSolverOwner ls_;
  NonlinearSolverOwner nls_;
  CvodeMemOwner mem_;
};

}  // namespace balsim::detail
