// SPDX-License-Identifier: MIT
#pragma once
// Kick-drift-kick leapfrog and CFL time-step control.
#include <algorithm>
#include <cmath>
#include <limits>

#include "shatter/core/error.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/time/concepts.hpp"

namespace shatter::time {

/// \brief Kick-drift-kick leapfrog (velocity Verlet): v += dt/2 a; x += dt v; [rates at the new
/// positions with the half-step velocity]; v += dt/2 a. Second order, time reversible for
/// conservative forces. The step is dt = cfl * min_i h_i / (c_i + |v_i|) (Monaghan 1992),
/// with c the longitudinal sound speed sqrt((K + 4G/3)/rho) so the fastest wave is resolved.
struct Leapfrog {
  static constexpr const char* name = "leapfrog-kdk";
  double cfl = 0.3;  ///< Courant number, 0.1-0.4 for solids

  Leapfrog() = default;
  explicit Leapfrog(double c) : cfl(c) {
    require(c > 0.0 && c <= 1.0, "Leapfrog", "Courant number cfl", c, "(0, 1]");
  }

  template <int Dim, class Real>
  void kick(Particles<Dim, Real>& ps, Real half_dt) const {
    parallel_for(0, ps.size(), [&](std::size_t i) { ps.v[i] += half_dt * ps.a[i]; });
  }
  template <int Dim, class Real>
  void drift(Particles<Dim, Real>& ps, Real dt) const {
    parallel_for(0, ps.size(), [&](std::size_t i) { ps.x[i] += dt * ps.v[i]; });
  }
  /// CFL limit [s] over particles [0, n) (the owned ones: a ghost's velocity dates from the last
  /// exchange, half a kick ago).
  template <int Dim, class Real>
  Real stable_dt(const Particles<Dim, Real>& ps,
                 std::size_t n = std::numeric_limits<std::size_t>::max()) const {
    const Real m =
        parallel_min<Real>(0, std::min(n, ps.size()), std::numeric_limits<Real>::infinity(),
                           [&](std::size_t i) { return ps.h[i] / (ps.c[i] + ps.v[i].norm()); });
    return Real(cfl) * m;
  }
};

static_assert(Integrator<Leapfrog>);

}  // namespace shatter::time
