// SPDX-License-Identifier: MIT
// Pseudo-springs attach to the pairs of t = 0, so a scheme with bonds and ordinary SPH (a list
// rebuilt every step) is refused with one readable message (check_scheme). Positive control:
// with SHATTER_COMPILE_CONTROL the scheme keeps fixed connectivity and compiles.
#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/bond/rules.hpp"
#include "shatter/solver/scheme.hpp"

struct Springs : shatter::SchemeDefaults<2> {
  using Bonds = shatter::bond::PseudoSpring<shatter::bond::MeanDamage>;
#ifndef SHATTER_COMPILE_CONTROL
  using Interaction = shatter::sph::AllNeighbours;
#endif
};
static_assert(shatter::check_scheme<Springs>());
