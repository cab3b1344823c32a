// balsim — optimised serial N_Vector kernels for CVODE (see fast_nvector.hpp).
// Each kernel computes, element by element, exactly the expression nvector_serial.c
// (SUNDIALS 6.4) computes for the same arguments; loops are plain so that the compiler may
// vectorise the element-wise ones (independent elements: no change of rounding) while the
// reductions keep their sequential order (no -ffast-math, -ffp-contract=off project-wide).
#include "fast_nvector.hpp"

#include <cmath>

namespace balsim::detail {
namespace {

using Real = sunrealtype;
using Index = sunindextype;

inline Index len(N_Vector v) noexcept { return NV_LENGTH_S(v); }
inline Real* data(N_Vector v) noexcept { return NV_DATA_S(v); }

/// z_i = f(x_i, y_i). In-place calls (z is x or y, the common case in CVODE) read through
/// z's pointer, so that the compiler's run-time overlap check (z vs the other operand) passes
/// and the vectorised loop runs; distinct N_Vectors never overlap partially.
template <class F>
inline void map2(Index n, const Real* xd, const Real* yd, Real* zd, F f) {
  if (zd == xd) {
    for (Index i = 0; i < n; ++i) zd[i] = f(zd[i], yd[i]);
  } else if (zd == yd) {
    for (Index i = 0; i < n; ++i) zd[i] = f(xd[i], zd[i]);
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = f(xd[i], yd[i]);
  }
}

/// z_i = f(x_i).
template <class F>
inline void map1(Index n, const Real* xd, Real* zd, F f) {
  if (zd == xd) {
    for (Index i = 0; i < n; ++i) zd[i] = f(zd[i]);
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = f(xd[i]);
  }
}

// z = a x + b y with the special cases of N_VLinearSum_Serial. All of them but two are the
// same floating-point operations as a·x + b·y (multiplications by ±1 are exact, the order of
// the two addends is irrelevant); a == b computes a·(x + y) and a == −b computes a·(x − y).
void linear_sum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  const Index n = len(x);
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real* zd = data(z);
  const bool plain = a == 1.0 || b == 1.0 || a == -1.0 || b == -1.0;
  if (!plain && a == b)
    map2(n, xd, yd, zd, [a](Real u, Real v) { return a * (u + v); });
  else if (!plain && a == -b)
    map2(n, xd, yd, zd, [a](Real u, Real v) { return a * (u - v); });
  else if (b == 1.0)
    map2(n, xd, yd, zd, [a](Real u, Real v) { return a * u + v; });
  else if (a == 1.0)
    map2(n, xd, yd, zd, [b](Real u, Real v) { return b * v + u; });
  else
    map2(n, xd, yd, zd, [a, b](Real u, Real v) { return a * u + b * v; });
}

void set_const(Real c, N_Vector z) {
  const Index n = len(z);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = c;
}

void prod(N_Vector x, N_Vector y, N_Vector z) {
  map2(len(x), data(x), data(y), data(z), [](Real u, Real v) { return u * v; });
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  map2(len(x), data(x), data(y), data(z), [](Real u, Real v) { return u / v; });
}

// N_VScale_Serial: x <- c x, copy (c = 1), negation (c = −1) or c x: all equal to c·x.
void scale(Real c, N_Vector x, N_Vector z) {
  map1(len(x), data(x), data(z), [c](Real u) { return c * u; });
}

// z = Σ c_j X_j as SUNDIALS' fallback for an unset nvlinearcombination computes it
// (nvector.c: N_VScale(c_0, X_0, z), then N_VLinearSum(c_j, X_j, 1, z, z) for j = 1 …, which
// the b == 1 case of linear_sum above computes as c_j·x + z): per element, in the same order,
// so bit-identical, without nvec calls through the ops table. An X_j (j ≥ 1) that is z:
// the fallback's own sequence of calls.
int linear_combination(int nvec, Real* c, N_Vector* X, N_Vector z) {
  const Index n = len(z);
  Real* zd = data(z);
  bool aliased = false;  // z among X_1 …: the fallback's sequence of calls itself
  for (int j = 1; j < nvec; ++j) aliased = aliased || data(X[j]) == zd;
  if (aliased) {
    scale(c[0], X[0], z);
    for (int j = 1; j < nvec; ++j) linear_sum(c[j], X[j], 1.0, z, z);
    return 0;
  }
  map1(n, data(X[0]), zd, [a = c[0]](Real u) { return a * u; });
  // Up to four X_j per pass over z: z_i = c_{j+1} x_{j+1,i} + (c_j x_{j,i} + z_i) is the same
  // operations in the same order as two passes (no contraction: -ffp-contract=off), with z
  // loaded and stored once (ERKStep's stages and solutions: 2–7 vectors per call).
  Real* __restrict zr = zd;
  int j = 1;
  for (; j + 3 < nvec; j += 4) {
    const Real* __restrict x0 = data(X[j]);
    const Real* __restrict x1 = data(X[j + 1]);
    const Real* __restrict x2 = data(X[j + 2]);
    const Real* __restrict x3 = data(X[j + 3]);
    const Real a0 = c[j], a1 = c[j + 1], a2 = c[j + 2], a3 = c[j + 3];
    for (Index i = 0; i < n; ++i) zr[i] = a3 * x3[i] + (a2 * x2[i] + (a1 * x1[i] + (a0 * x0[i] + zr[i])));
  }
  for (; j + 1 < nvec; j += 2) {
    const Real* __restrict x0 = data(X[j]);
    const Real* __restrict x1 = data(X[j + 1]);
    const Real a0 = c[j], a1 = c[j + 1];
    for (Index i = 0; i < n; ++i) zr[i] = a1 * x1[i] + (a0 * x0[i] + zr[i]);
  }
  for (; j < nvec; ++j) {
    const Real* __restrict xj = data(X[j]);
    const Real a = c[j];
    for (Index i = 0; i < n; ++i) zr[i] = a * xj[i] + zr[i];
  }
  return 0;
}

void abs_v(N_Vector x, N_Vector z) {
  map1(len(x), data(x), data(z), [](Real u) { return std::fabs(u); });
}

void inv(N_Vector x, N_Vector z) {
  map1(len(x), data(x), data(z), [](Real u) { return 1.0 / u; });
}

void add_const(N_Vector x, Real b, N_Vector z) {
  map1(len(x), data(x), data(z), [b](Real u) { return u + b; });
}

Real dot(N_Vector x, N_Vector y) {
  const Index n = len(x);
  const Real *xd = data(x), *yd = data(y);
  Real sum = 0.0;
  for (Index i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

Real max_norm(N_Vector x) {
  const Index n = len(x);
  const Real* xd = data(x);
  Real m = 0.0;
  for (Index i = 0; i < n; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}

Real wsqr_sum(N_Vector x, N_Vector w) {
  const Index n = len(x);
  const Real *xd = data(x), *wd = data(w);
  Real sum = 0.0;
  for (Index i = 0; i < n; ++i) {
    const Real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

Real wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum(x, w) / static_cast<Real>(len(x))); }

Real min_v(N_Vector x) {
  const Index n = len(x);
  const Real* xd = data(x);
  Real m = xd[0];
  for (Index i = 1; i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

void compare(Real c, N_Vector x, N_Vector z) {
  const Index n = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}

booleantype inv_test(N_Vector x, N_Vector z) {
  const Index n = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  booleantype ok = SUNTRUE;
  for (Index i = 0; i < n; ++i) {
    if (xd[i] == 0.0)
      ok = SUNFALSE;
    else
      zd[i] = 1.0 / xd[i];
  }
  return ok;
}

}  // namespace

void use_fast_serial_kernels(N_Vector v) noexcept {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = set_const;
  o->nvprod = prod;
  o->nvdiv = div;
  o->nvscale = scale;
  o->nvabs = abs_v;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvdotprodlocal = dot;
  o->nvmaxnorm = max_norm;
  o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwsqrsumlocal = wsqr_sum;
  o->nvmin = min_v;
  o->nvminlocal = min_v;
  o->nvcompare = compare;
  o->nvinvtest = inv_test;
  o->nvinvtestlocal = inv_test;
  o->nvlinearcombination = linear_combination;
}

}  // namespace balsim::detail
