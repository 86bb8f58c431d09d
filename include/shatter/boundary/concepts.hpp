// SPDX-License-Identifier: MIT
#pragma once
// Boundary conditions: forces or constraints on particles from outside the bodies (rigid walls,
// symmetry planes, prescribed motion), applied after the pair pass and contact.
#include <concepts>
#include <span>

#include "shatter/core/particles.hpp"

namespace shatter::boundary {

/// \brief No boundary conditions: free surfaces everywhere; nothing is stored or called.
struct None {
  static constexpr bool enabled = false;
  static constexpr const char* name = "none";
};

/// \brief What the driver calls on a boundary policy B. Every policy has `enabled` and `name`;
/// an enabled one has `b.add_forces(ps, body_spacing, dt)`, which adds its accelerations to ps.a
/// after the pair pass and contact and returns the shortest time scale it introduces [s] (+inf
/// for none; the step stays below a CFL fraction of it); `b.energy(ps, body_spacing)`, the energy
/// its conservative forces store now [J], and `b.work()`, the work its other forces have done on
/// the particles so far [J] (friction: <= 0), both per unit depth in 2D, per unit area in 1D.
// Kept by hand: clang-format 14 mangles a conjunction of requires-expressions.
// clang-format off
template <class B, int Dim = 2, class Real = double>
concept Boundary = requires {
  { B::enabled } -> std::convertible_to<bool>;
  { B::name } -> std::convertible_to<const char*>;
} && (!B::enabled || requires(B& b, Particles<Dim, Real>& ps, std::span<const Real> s, Real dt) {
  { b.add_forces(ps, s, dt) } -> std::convertible_to<Real>;
  { b.work() } -> std::convertible_to<double>;
  { b.energy(ps, s) } -> std::convertible_to<double>;
});
// clang-format on

}  // namespace shatter::boundary
