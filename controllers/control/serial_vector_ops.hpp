// Optimized serial N_Vector operations for CVODE, the same arithmetic as SUNDIALS' own
// (nvector_serial.c, 6.4: the same special cases and the same order of operations, so the same
// bits), compiled with the project's flags: the distribution's libsundials_nvecserial is built
// without optimization (every element goes through the stack), and its vector operations were a
// half of a transient run's instructions. (No fused multiply-adds: the default x86-64 target has
// none, and HHV_NATIVE builds with -ffp-contract=off.)
#pragma once

#include <nvector/nvector_serial.h>

namespace hhv::control {

/// Replaces the standard operations of a serial vector (and of every vector later cloned from it:
/// clones copy the operation table) by the optimized ones.
void use_optimized_operations(N_Vector v);

}  // namespace hhv::control
