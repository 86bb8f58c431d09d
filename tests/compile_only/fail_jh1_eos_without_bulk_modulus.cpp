// SPDX-License-Identifier: MIT
// JH-1 bulking needs the EOS's initial bulk modulus: an EOS without bulk_modulus() must be
// rejected when JH1 is instantiated (this must not compile). Positive control: with
// SHATTER_COMPILE_CONTROL defined the EOS has bulk_modulus() and the file compiles.
#include "shatter/material/strength/jh1.hpp"

struct NoBulk {
  using Real = double;
  double reference_density() const { return 1; }
  double pressure(double mu, double) const { return mu; }
  double dp_drho(double, double) const { return 1; }
#ifdef SHATTER_COMPILE_CONTROL
  double bulk_modulus() const {
    return 1;
  }
#endif
};
shatter::material::JH1<NoBulk>* p = nullptr;
static_assert(sizeof(shatter::material::JH1<NoBulk>) > 0);
