// SPDX-License-Identifier: MIT
#pragma once
// Run-time health check: stops a run with a clear message instead of letting NaN spread.
#include <cmath>
#include <cstddef>
#include <limits>

#include <fmt/format.h>

#include "shatter/core/error.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"

namespace shatter::solver {

/// \brief Limits of the health check.
struct HealthLimits {
  /// A particle faster than this is a runaway [m/s]; 0 selects 10 x the fastest sound speed
  /// at t = 0 (no solid-impact problem in this library's range comes near that).
  double max_velocity = 0.0;
  /// The run stops when the time step falls below this fraction of the first step.
  double min_dt_fraction = 1e-3;
};

namespace detail {
template <int Dim, class Real>
const char* what_is_wrong(const Particles<Dim, Real>& ps, std::size_t i, double vmax) {
  if (!ps.x[i].allFinite()) return "position is not finite";
  if (!ps.v[i].allFinite()) return "velocity is not finite";
  if (!std::isfinite(ps.rho[i]) || !(ps.rho[i] > 0)) return "density is not finite and positive";
  if (!std::isfinite(ps.p[i])) return "pressure is not finite";
  for (double s : ps.S[i].c)
    if (!std::isfinite(s)) return "deviatoric stress is not finite";
  if (!std::isfinite(ps.e[i])) return "internal energy is not finite";
  if (!(ps.v[i].norm() <= vmax)) return "runaway velocity";
  return nullptr;
}
}  // namespace detail

/// \brief Throws HealthError naming the step, time, particle (id at creation), its position
/// and what went wrong, on NaN/Inf, a runaway velocity or a collapsing time step.
/// Every rank takes part in the global reductions of `comm` (solver/communication.hpp), so all
/// stop together; the rank that holds the bad particle names it.
template <int Dim, class Real, class Comm>
void health_check(const Particles<Dim, Real>& ps, HealthLimits& lim, std::size_t step, Real t,
                  Real dt, Real dt_initial, const Comm& comm) {
  if (lim.max_velocity <= 0.0) {
    Real cmax = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) cmax = std::max(cmax, ps.c[i]);
    lim.max_velocity = 10.0 * double(-comm.min(-cmax));
  }
  const double vmax = lim.max_velocity;
  const Real none = std::numeric_limits<Real>::infinity();
  const Real bad = parallel_min<Real>(0, ps.size(), none, [&](std::size_t i) {
    return detail::what_is_wrong(ps, i, vmax) ? Real(i) : none;
  });
  if (comm.any(bad < none)) {
    if (!(bad < none))
      throw HealthError(
          fmt::format("health check failed at step {} (t = {:.6g} s) on another rank", step, t));
    const auto i = static_cast<std::size_t>(bad);
    std::string pos;
    for (int d = 0; d < Dim; ++d) pos += fmt::format("{}{:.6g}", d ? ", " : "", ps.x[i][d]);
    throw HealthError(fmt::format(
        "health check failed at step {} (t = {:.6g} s): particle {} (body {}) at ({}) m: {} "
        "(|v| = {:.6g} m/s, rho = {:.6g} kg/m^3, p = {:.6g} Pa; runaway limit {:.6g} m/s)",
        step, t, ps.id[i], ps.body[i], pos, detail::what_is_wrong(ps, i, vmax), ps.v[i].norm(),
        ps.rho[i], ps.p[i], vmax));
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
