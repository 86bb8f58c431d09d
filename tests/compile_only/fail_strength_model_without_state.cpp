// SPDX-License-Identifier: MIT
// A model without a State type is not a StrengthModel: this must not compile. Positive control:
// with SHATTER_COMPILE_CONTROL it has State, update and damage, and the file compiles.
#include "shatter/material/strength/concepts.hpp"

struct NoState {
  using Real = double;
  static constexpr bool has_damage = false;
  const char* name() const { return "x"; }
  double reference_density() const { return 1; }
  double shear_modulus() const { return 1; }
#ifdef SHATTER_COMPILE_CONTROL
  struct State {};
  void update(shatter::material::Point<double>&, State&) const {}
  double damage(const State&) const {
    return 0;
  }
#endif
};
static_assert(shatter::material::StrengthModel<NoState>);
