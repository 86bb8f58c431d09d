// SPDX-License-Identifier: MIT
// A model whose State owns memory cannot live in the solver's contiguous arrays: not a
// StrengthModel (this must not compile). Positive control: with SHATTER_COMPILE_CONTROL the
// State holds a plain array and the file compiles.
#include <array>
#include <vector>

#include "shatter/material/strength/concepts.hpp"

struct Heavy {
  using Real = double;
  struct State {
#ifdef SHATTER_COMPILE_CONTROL
    std::array<double, 4> history;
#else
    std::vector<double> history;
#endif
  };
  static constexpr bool has_damage = false;
  const char* name() const {
    return "heavy";
  }
  double reference_density() const {
    return 1;
  }
  double shear_modulus() const {
    return 1;
  }
  void update(shatter::material::Point<double>&, State&) const {}
  double damage(const State&) const {
    return 0;
  }
};
static_assert(shatter::material::StrengthModel<Heavy>);
