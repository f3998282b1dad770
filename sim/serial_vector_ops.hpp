// Compiled replacements for the SUNDIALS serial N_Vector operations CVODE calls on every
// step (docs/design.md "The per-frame hot path").
//
// Debian 12's libsundials-dev 6.4.1 is built without optimization: an 8-element
// N_VLinearSum_Serial costs about 330 instructions, and the serial vector operations were
// 130 M of the 185 M instructions CVODE itself spent in 6 h of the Fig. 9 run (callgrind).
// SUNDIALS lets an application supply its own operations for a vector (the N_Vector ops
// table, copied into every clone); these are the serial ones compiled with the project,
// with the same special cases in the same order and the same floating-point operations,
// so a run's numbers do not change by one bit (tests/sim/serial_vector_ops_test.cpp).
//
// The fused operations (linear combination, scale-add-multi, scale of a vector array) are
// the sequences SUNDIALS runs when a vector has none (sundials_nvector.c): a scale, then
// one axpy per further vector. The library's own fused serial versions round differently.
#pragma once

#include <sundials/sundials_nvector.h>

namespace tiltops::sim {

// Sets v's operations to the compiled ones. v must be a serial vector (N_VNew_Serial);
// vectors cloned from it afterwards (CVODE's internal ones) inherit them.
void UseCompiledSerialOps(N_Vector v);

}  // namespace tiltops::sim
