// SPDX-License-Identifier: MIT
#pragma once
// The policies of a scheme as a run holds them, and the clock of a run: what every phase of the
// step (solver/step.hpp, solver/ghosts.hpp) takes besides the state.
#include <cstddef>
#include <limits>

#include "shatter/solver/health.hpp"
#include "shatter/solver/scheme.hpp"

namespace shatter::solver {

/// \brief The runtime parameters of every policy of scheme S. Empty "off" policies take no
/// space. Simulation<S> derives from it, so `sim.viscosity = ...` sets a parameter.
template <Scheme S>
struct Policies {
  [[no_unique_address]] typename S::Interaction interaction{};
  [[no_unique_address]] typename S::Correction correction{};
  [[no_unique_address]] typename S::Viscosity viscosity{};
  [[no_unique_address]] typename S::Hourglass hourglass{};
  [[no_unique_address]] typename S::ArtificialStress artificial_stress{};
  [[no_unique_address]] typename S::Contact contact{};
  [[no_unique_address]] typename S::Bonds bonds{};
  [[no_unique_address]] typename S::Boundaries boundaries{};
  [[no_unique_address]] typename S::Integrator integrator{};
  [[no_unique_address]] typename S::Communication communication{};
  HealthLimits health{};
};

/// \brief Time and step bookkeeping of a run, kept with the state (a checkpoint needs it).
template <class Real>
struct Clock {
  Real t = 0, dt = 0, dt_initial = 0;  ///< [s]
  std::size_t steps = 0;
  std::size_t layout_version = 0;  ///< bumped by every re-sort
  std::size_t correction_fallbacks = 0;
  int since_resort = 0;
  Real contact_time = std::numeric_limits<Real>::infinity();   ///< [s], see time_step
  Real boundary_time = std::numeric_limits<Real>::infinity();  ///< [s]
  /// A pair-form dissipation's largest eigenvalue over Gershgorin's bound on it, 1.1 times the
  /// power method's estimate at its last iteration, at most 1 (0: none; see
  /// dissipation_spectrum and time_step).
  Real dissipation_ratio = 0;
  template <class Ar>
  void serialize(Ar& ar) {
    ar(t, dt, dt_initial, steps, layout_version, correction_fallbacks, since_resort, contact_time,
       boundary_time, dissipation_ratio);
  }
};

}  // namespace shatter::solver
