// SPDX-License-Identifier: MIT
// Kernels are normalised for 1, 2 and 3 dimensions only; asking for the gradient in 4 must not
// compile (rather than silently using the 3D normalisation). Positive control: the same call in
// 3 dimensions compiles (SHATTER_COMPILE_CONTROL).
#include "shatter/kernel/wendland_c2.hpp"

#ifdef SHATTER_COMPILE_CONTROL
constexpr int dim = 3;
#else
constexpr int dim = 4;
#endif
double g = shatter::kernel::WendlandC2::dW<dim>(0.5, 1.0);
