// SPDX-License-Identifier: MIT
// Every policy names itself for the summaries (a mistyped override then shows): a viscosity
// without name is refused. Positive control: SHATTER_COMPILE_CONTROL adds the name.
#include "shatter/sph/concepts.hpp"

struct Anonymous {
  static constexpr bool enabled = true;
#ifdef SHATTER_COMPILE_CONTROL
  static constexpr const char* name = "anonymous";
#endif
  double pi(double, double, double, double, double) const {
    return 0;
  }
};
static_assert(shatter::sph::Viscosity<Anonymous>);
