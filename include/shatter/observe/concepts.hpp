// SPDX-License-Identifier: MIT
#pragma once
#include <concepts>

namespace shatter::observe {

/// \brief Something the driver calls while it runs: `on_step(sim)` after every step; optional
/// `on_start(sim)` before the first step and `on_end(sim)` after the last (or when the health
/// check stops the run, so the last state is written). Observers only read the simulation. The
/// driver (solver/simulation.hpp) asserts this requirement with the same requires-expression
/// (solver/ may not include observe/) and calls the optional two only when they exist.
template <class O, class Sim>
concept Observer = requires(O& o, const Sim& s) {
  o.on_step(s);
};

}  // namespace shatter::observe
