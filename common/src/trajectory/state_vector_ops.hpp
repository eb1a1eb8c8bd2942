// Private to the CVODE integrator: the serial N_Vector's hottest operations for the
// engine's 13-element state. CVODE's Adams steps spend most of their own time in
// N_VLinearSum, N_VScale and N_VWrmsNorm on these short vectors, where the library's
// generic loops (a call, a length and a case analysis per operation) cost several times
// the arithmetic. The replacements do the same floating-point operations in the same
// order, case by case, so every result is the same bits as the library's.
#pragma once

#include <nvector/nvector_serial.h>

namespace ragmop::detail {

// Installs the operations on v (a serial vector of kStateSize elements; another length
// keeps the library's) and returns it; vectors cloned from v inherit them.
N_Vector with_state_vector_ops(N_Vector v);

}  // namespace ragmop::detail
