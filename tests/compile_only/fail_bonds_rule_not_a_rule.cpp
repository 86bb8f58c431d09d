// SPDX-License-Identifier: MIT
// Bonds that are enabled need a rule that is a BondRule (name and factor(f, D_i, D_j)): a rule
// without factor() is refused. Positive control: SHATTER_COMPILE_CONTROL gives it factor().
#include "shatter/bond/concepts.hpp"

struct NoFactor {
  static constexpr const char* name = "no-factor";
#ifdef SHATTER_COMPILE_CONTROL
  float factor(float f, double, double) const {
    return f;
  }
#endif
};
struct MyBonds {
  static constexpr bool enabled = true;
  static constexpr const char* name = "my-bonds";
  NoFactor rule;
};
static_assert(shatter::bond::Bonds<MyBonds>);
