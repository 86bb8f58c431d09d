// SPDX-License-Identifier: MIT
#pragma once
// Reductions of an observer's tallies over the ranks of a distributed run, through the
// simulation's communication policy (solver/communication.hpp): on one process each is the
// value itself. Every rank calls them at the same point, in the same order.
#include <cstddef>
#include <vector>

#include "shatter/core/types.hpp"

namespace shatter::observe {

/// Sum of x over the ranks.
template <class Sim, class T>
T global_sum(const Sim& sim, T x) {
  if constexpr (requires { sim.communication.sum(x); })
    return sim.communication.sum(x);
  else
    return x;
}
/// Component-wise sum of a vector over the ranks.
template <class Sim, int Dim>
Vec<Dim, double> global_sum(const Sim& sim, Vec<Dim, double> x) {
  for (int d = 0; d < Dim; ++d) x[d] = global_sum(sim, x[d]);
  return x;
}
/// Smallest x over the ranks.
template <class Sim, class T>
T global_min(const Sim& sim, T x) {
  if constexpr (requires { sim.communication.min(x); })
    return sim.communication.min(x);
  else
    return x;
}
/// Largest x over the ranks.
template <class Sim>
double global_max(const Sim& sim, double x) {
  return -global_min(sim, -x);
}

/// Every rank's values of `local`, concatenated in rank order (on every rank; `local` itself on
/// one process).
template <class Sim, class T>
std::vector<T> global_gather(const Sim& sim, const std::vector<T>& local) {
  if constexpr (requires { sim.communication.gather(local); })
    return sim.communication.gather(local);
  else
    return local;
}

/// This process's rank in a distributed run (0 on one process).
template <class Sim>
int rank_of(const Sim& sim) {
  if constexpr (requires { sim.communication.rank(); })
    return sim.communication.rank();
  else
    return 0;
}
/// The number of ranks of a distributed run (1 on one process).
template <class Sim>
int ranks_of(const Sim& sim) {
  if constexpr (requires { sim.communication.ranks(); })
    return sim.communication.ranks();
  else
    return 1;
}

/// Particles [0, owned) of the simulation are its own (the rest are ghosts: mirror images or
/// another rank's halo); all of them for a simulation that has no ghosts.
template <class Sim>
std::size_t owned_particles(const Sim& sim) {
  if constexpr (requires { sim.owned(); })
    return sim.owned();
  else
    return sim.particles().size();
}

}  // namespace shatter::observe
