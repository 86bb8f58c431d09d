// SPDX-License-Identifier: MIT
#pragma once
// Where a distributed run communicates. The step calls the policy at the two points where ghost
// data must be exchanged and at every global reduction; the serial policy does nothing, is an
// empty type, and every call inlines to its argument.
//
// The two exchange points follow the gather of a distributed SPH or peridynamics step (CabanaPD's
// solver gathers ghost data after the first half kick and again between its two force passes):
//   exchange_kinematics  after the first half kick, before the drift: x, v, m, h, rho of ghosts
//                        (the old stress power and pass 1 read them; ghosts drift with their
//                        owners' velocities, so their positions after the drift are the
//                        owners'), and migration of particles that crossed a domain boundary;
//   refresh              after the material update: stress factors, correction matrices, damage,
//                        density and sound speed of ghosts (bonds and pass 2 read them; the
//                        viscosity of pass 2 reads the new density).
#include <concepts>
#include <vector>

namespace shatter::solver {

/// \brief One process, no ghosts: nothing to exchange, reductions are the local values.
struct Serial {
  static constexpr bool enabled = false;
  static constexpr const char* name = "serial";

  template <class State>
  void exchange_kinematics(State&) const {}
  template <class State>
  void refresh(State&) const {}
  template <class T>
  T min(T local) const {
    return local;
  }
  template <class T>
  T sum(T local) const {
    return local;
  }
  bool any(bool local) const { return local; }
  /// Every rank's values in rank order: here the local ones.
  template <class T>
  std::vector<T> gather(const std::vector<T>& local) const {
    return local;
  }
  int rank() const { return 0; }
  int ranks() const { return 1; }
};

/// \brief A communication policy: `exchange_kinematics(state)` and `refresh(state)` at the two
/// exchange points; global `min`, `sum` (of doubles, in an order that does not depend on the
/// thread count) and `any`; `rank()` and `ranks()`. (Serial and solver::Mpi also gather
/// vectors of values from every rank, for observers and case analyses.)
template <class C, class State>
concept Communication = requires(C& c, State& s, double x, bool b) {
  { C::enabled } -> std::convertible_to<bool>;
  { C::name } -> std::convertible_to<const char*>;
  c.exchange_kinematics(s);
  c.refresh(s);
  { c.min(x) } -> std::convertible_to<double>;
  { c.sum(x) } -> std::convertible_to<double>;
  { c.any(b) } -> std::convertible_to<bool>;
  { c.rank() } -> std::convertible_to<int>;
  { c.ranks() } -> std::convertible_to<int>;
};

}  // namespace shatter::solver
