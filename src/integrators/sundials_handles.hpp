// balsim — private RAII owners for SUNDIALS objects and the one return-code checker.
// Included only by the CVODE and ARKODE ERKStep steppers. Every owner is a std::unique_ptr with a
// deleter calling the matching SUNDIALS destructor: non-copyable, movable, null-safe.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "balsim/error.hpp"

namespace balsim::detail {

struct ContextDeleter {
  void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct CvodeMemDeleter {
  void operator()(void* m) const noexcept { CVodeFree(&m); }
};
struct ErkMemDeleter {
  void operator()(void* m) const noexcept { ERKStepFree(&m); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix a) const noexcept { SUNMatDestroy(a); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver ls) const noexcept { SUNLinSolFree(ls); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver nls) const noexcept { SUNNonlinSolFree(nls); }
};

// SUNContext, N_Vector, … are pointer typedefs; unique_ptr wants the pointee type.
using ContextOwner = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorOwner = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using CvodeMemOwner = std::unique_ptr<void, CvodeMemDeleter>;
using ErkMemOwner = std::unique_ptr<void, ErkMemDeleter>;
using MatrixOwner = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverOwner =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverOwner =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;

/// Which family of return codes a flag belongs to (they share numbers, not names).
enum class FlagFamily { Cvode, LinearSolver, Arkode };

/// THE checker: a negative SUNDIALS return code becomes a SolverError naming the call,
/// the flag (number and CVODE/ARKODE name), t, and `detail` (CVODE's own message if captured).
/// Non-negative codes (success, root/tstop returns, warnings) pass through.
inline void check(int flag, const char* call, double t, const std::string& detail = {},
                  FlagFamily family = FlagFamily::Cvode) {
  if (flag >= 0) return;
  // Both name functions return a malloc'ed string that the caller must free.
  char* raw = family == FlagFamily::LinearSolver ? CVodeGetLinReturnFlagName(flag)
              : family == FlagFamily::Arkode     ? ERKStepGetReturnFlagName(flag)
                                                 : CVodeGetReturnFlagName(flag);
  std::string reason = raw != nullptr ? raw : "unknown flag";
  std::free(raw);
  if (!detail.empty()) reason += ": " + detail;
  throw SolverError(call, flag, t, reason);
}

/// A constructor that returned null (allocation failure) → check(CV_MEM_FAIL, call, t).
template <class P>
P require(P ptr, const char* call, double t) {
  if (ptr == nullptr) check(CV_MEM_FAIL, call, t, "returned NULL");
  return ptr;
}

}  // namespace balsim::detail
