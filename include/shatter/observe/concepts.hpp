// SPDX-License-Identifier: MIT
#pragma once
#include <concepts>

namespace shatter::observe {

/// \brief Something the driver calls while it runs: `on_step(sim)` after every step; optional
/// `on_start(sim)` before the first step and `on_end(sim)` after the last (or when the health
/// check stops the run, so the last state is written). Observers only read the simulation. The
/// driver (solver/simulation.hpp) checks the optional calls with the same requires-expressions.
template <class O, class Sim>
concept Observer = requires(O& o, const Sim& s) {
  o.on_step(s);
};

template <class O, class Sim>
void notify_start(O& o, const Sim& s) {
  if constexpr (requires { o.on_start(s); }) o.on_start(s);
}
template <class O, class Sim>
void notify_end(O& o, const Sim& s) {
  if constexpr (requires { o.on_end(s); }) o.on_end(s);
}

}  // namespace shatter::observe
