// SPDX-License-Identifier: MIT
// An EOS without dp_drho (the sound speed the time step needs) is rejected: must not compile.
// Positive control: with SHATTER_COMPILE_CONTROL defined the missing member is there and the
// file compiles, so the failure can only come from dp_drho.
#include "shatter/material/eos/concepts.hpp"

struct NoSlope {
  using Real = double;
  double reference_density() const { return 1; }
  double pressure(double mu, double) const { return mu; }
#ifdef SHATTER_COMPILE_CONTROL
  double dp_drho(double, double) const {
    return 1;
  }
#endif
};
static_assert(shatter::material::EquationOfState<NoSlope>);
