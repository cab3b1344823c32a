// balsim — private: compiled-in kernels for the serial N_Vector operations CVODE calls on
// every step (CVODE and ERKStep).
//
// Why: Debian's libsundials 6.4.1 is built without optimisation (its vector loops spill every
// index and pointer to the stack: ~20 instructions per element), and for our 14–18-component
// state the vector kernels were the larger part of CVODE's own cost per step (docs/performance.md).
// These replacements are ordinary optimised loops with exactly the per-element arithmetic of
// nvector_serial.c (the same special cases of N_VLinearSum — notably c(x+y) when a == b and
// c(x−y) when a == −b —, the same summation order in the reductions, no FMA contraction), so
// every result is bit-identical; tests/test_cvode.cpp checks that against the stock kernels.
// The one fused operation set is N_VLinearCombination (ERKStep's stages and solutions, ARKODE's
// Hermite interpolant: 40 calls per ERK step): computed element by element in the order of
// SUNDIALS' fallback for an unset one, so bit-identical too; the other fused and vector-array
// operations stay unset, and SUNDIALS' fallbacks call the standard operations above.
#pragma once

#include <nvector/nvector_serial.h>

namespace balsim::detail {

/// Replaces the standard operations of a serial vector's ops table by the compiled-in
/// kernels. Clones made afterwards (N_VClone: CVODE's and the nonlinear solver's work
/// vectors) copy the table and so use them too. `v` must be an NVECTOR_SERIAL vector.
void use_fast_serial_kernels(N_Vector v) noexcept;

}  // namespace balsim::detail
