// SPDX-License-Identifier: MIT
#pragma once
// Run-time health check: stops a run with a clear message instead of letting NaN spread.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "shatter/core/error.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"

namespace shatter::solver {

/// \brief Limits of the health check. A runaway particle in an impact shows itself first as a
/// density far from any the material reaches, a speed several times the impact velocity, or a
/// time step that collapses as that particle's sound speed or contact stiffness explodes; the
/// check stops the run at the first of these instead of letting it spread (compare the density
/// factors of AUTODYN's SPH cut-offs and LAMMPS smd/tlsph's det F range [0.2, 2],
/// shared/reference/failed-material-notes.md §5).
struct HealthLimits {
  /// A particle faster than this is a runaway [m/s]; 0 selects `velocity_factor` x the largest
  /// particle speed at the first check (the scene's impact velocity), or 10 x the fastest sound
  /// speed when nothing moves then.
  double max_velocity = 0.0;
  /// Runaway speed in units of the largest initial speed [-]. 4: a free surface moves at
  /// most about twice the particle velocity behind the wave, and spall scabs and the fastest
  /// ejecta of the impacts in this library's range stay below that.
  double velocity_factor = 4.0;
  /// Bounds of rho / rho0 (rho0 the body's reference density) [-]. Ceramics and metals reach
  /// rho / rho0 ~ 1.3 at 100 GPa; an SPH particle outside [0.2, 3] has left the continuum.
  double min_density_ratio = 0.2, max_density_ratio = 3.0;
  /// The run stops when the time step falls below this fraction of the first step [-]: the
  /// sound speed of a compressed ceramic rises by tens of percent, not fourfold.
  double min_dt_fraction = 0.25;
};

namespace detail {
template <int Dim, class Real>
const char* what_is_wrong(const Particles<Dim, Real>& ps, std::size_t i, double vmax, double rho0,
                          const HealthLimits& lim) {
  if (!ps.x[i].allFinite()) return "position is not finite";
  if (!ps.v[i].allFinite()) return "velocity is not finite";
  if (!std::isfinite(ps.rho[i]) || !(ps.rho[i] > 0)) return "density is not finite and positive";
  if (!std::isfinite(ps.p[i])) return "pressure is not finite";
  for (double s : ps.S[i].c)
    if (!std::isfinite(s)) return "deviatoric stress is not finite";
  if (!std::isfinite(ps.e[i])) return "internal energy is not finite";
  if (!(ps.v[i].norm() <= vmax)) return "runaway velocity";
  if (rho0 > 0) {
    const double ratio = double(ps.rho[i]) / rho0;
    if (ratio < lim.min_density_ratio) return "density ratio rho/rho0 below the lower bound";
    if (ratio > lim.max_density_ratio) return "density ratio rho/rho0 above the upper bound";
  }
  return nullptr;
}
}  // namespace detail

/// \brief Throws HealthError naming the step, time, particle (id at creation), its body, its
/// position and what went wrong: NaN/Inf, a runaway velocity, a density ratio out of bounds or a
/// collapsing time step. `bodies` gives each body's name and reference density (name, rho0;
/// solver::BodyInfo); the particles [0, owned) are checked (ghosts are copies).
/// Every rank takes part in the global reductions of `comm` (solver/communication.hpp), so all
/// stop together; the rank that holds the bad particle names it.
/// \brief Resolves the runaway speed (HealthLimits::max_velocity = 0) from the state at t = 0;
/// the driver calls it once at initialisation, health_check otherwise at its first call.
template <int Dim, class Real, class Comm>
void resolve_health_limits(const Particles<Dim, Real>& ps, std::size_t owned, HealthLimits& lim,
                           const Comm& comm) {
  if (lim.max_velocity <= 0.0) {
    Real cmax = 0, vmax0 = 0;
    for (std::size_t i = 0; i < owned; ++i) {
      cmax = std::max(cmax, ps.c[i]);
      vmax0 = std::max(vmax0, Real(ps.v[i].norm()));
    }
    vmax0 = -comm.min(-vmax0);
    lim.max_velocity =
        vmax0 > Real(0) ? lim.velocity_factor * double(vmax0) : 10.0 * double(-comm.min(-cmax));
  }
}

template <int Dim, class Real, class Bodies, class Comm>
void health_check(const Particles<Dim, Real>& ps, std::size_t owned, const Bodies& bodies,
                  HealthLimits& lim, std::size_t step, Real t, Real dt, Real dt_initial,
                  const Comm& comm) {
  resolve_health_limits(ps, owned, lim, comm);
  const double vmax = lim.max_velocity;
  auto rho0 = [&](std::size_t i) { return double(bodies[ps.body[i]].rho0); };
  const Real none = std::numeric_limits<Real>::infinity();
  const Real bad = parallel_min<Real>(0, owned, none, [&](std::size_t i) {
    return detail::what_is_wrong(ps, i, vmax, rho0(i), lim) ? Real(i) : none;
  });
  if (comm.any(bad < none)) {
    if (!(bad < none))
      throw HealthError(
          fmt::format("health check failed at step {} (t = {:.6g} s) on another rank", step, t));
    const auto i = static_cast<std::size_t>(bad);
    std::string pos;
    for (int d = 0; d < Dim; ++d) pos += fmt::format("{}{:.6g}", d ? ", " : "", ps.x[i][d]);
    throw HealthError(fmt::format(
        "health check failed at step {} (t = {:.6g} s): particle {} of body {} '{}' at ({}) m: {} "
        "(|v| = {:.6g} m/s, rho = {:.6g} kg/m^3 = {:.4g} rho0, p = {:.6g} Pa; runaway limit "
        "{:.6g} m/s, density ratio bounds [{:g}, {:g}])",
        step, t, ps.id[i], ps.body[i], bodies[ps.body[i]].name, pos,
        detail::what_is_wrong(ps, i, vmax, rho0(i), lim), ps.v[i].norm(), ps.rho[i],
        rho0(i) > 0 ? double(ps.rho[i]) / rho0(i) : 0.0, ps.p[i], vmax, lim.min_density_ratio,
        lim.max_density_ratio));
  }
  if (!(dt >= Real(lim.min_dt_fraction) * dt_initial)) {
    throw HealthError(fmt::format(
        "health check failed at step {} (t = {:.6g} s): time step collapsed to {:.6g} s, below "
        "{:g} of the first step ({:.6g} s)",
        step, t, dt, lim.min_dt_fraction, dt_initial));
  }
}

}  // namespace shatter::solver

namespace shatter {
using solver::health_check;
using solver::HealthLimits;
}  // namespace shatter
