// SPDX-License-Identifier: MIT
#pragma once
#include <concepts>

#include "shatter/core/particles.hpp"

namespace shatter::time {

/// \brief A time integrator of the kick-drift-kick family: `name`; `cfl`, the Courant number;
/// `kick(ps, half_dt)` (v += half_dt a), `drift(ps, dt)` (x += dt v) and `stable_dt(ps)`, the
/// step its stability allows [s] (the driver takes the global minimum with other limits).
template <class I>
concept Integrator = requires(const I& it, Particles<2, double>& ps, double dt) {
  { I::name } -> std::convertible_to<const char*>;
  { it.cfl } -> std::convertible_to<double>;
  it.kick(ps, dt);
  it.drift(ps, dt);
  { it.stable_dt(ps) } -> std::convertible_to<double>;
};

}  // namespace shatter::time
