// SPDX-License-Identifier: MIT
#pragma once
// Signal tools for measured histories: interpolation, the L1 error against a reference, first
// crossings of a level, the pullback of a spall signal.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace shatter::analysis {

namespace detail {
/// Exact integral of |y| over [t0, t1] for y linear from y0 to y1.
inline double abs_linear_integral(double t0, double t1, double y0, double y1) {
  const double dt = t1 - t0;
  if (dt <= 0) return 0;
  if (y0 * y1 >= 0) return 0.5 * dt * (std::abs(y0) + std::abs(y1));
  const double f = y0 / (y0 - y1);
  return 0.5 * dt * (f * std::abs(y0) + (1 - f) * std::abs(y1));
}
inline double interpolate(const std::vector<double>& t, const std::vector<double>& y, double s) {
  if (t.empty() || s < t.front()) return 0.0;
  if (s >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), s);
  const std::size_t hi = std::size_t(it - t.begin()), lo = hi - 1;
  const double f = (s - t[lo]) / (t[hi] - t[lo]);
  return y[lo] + f * (y[hi] - y[lo]);
}
}  // namespace detail

/// \brief Normalised L1 error of a history (t, y), linear between samples and 0 before the
/// first, against `ref` on [t0, t1]: int |y - y_ref| dt / (v (t1 - t0)), integrated exactly
/// piecewise (the same norm as ../shared/reference/plate_impact_l1.py, so figures compare with
/// the LAMMPS SMD runs scored by that script).
template <class Ref>
double l1_error(const std::vector<double>& t, const std::vector<double>& y, const Ref& ref,
                double t0, double t1) {
  std::vector<double> nodes{t0, t1};
  for (double s : t)
    if (s > t0 && s < t1) nodes.push_back(s);
  for (double s : ref.jumps(t0, t1)) nodes.push_back(s);
  std::sort(nodes.begin(), nodes.end());
  double total = 0;
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const double a = nodes[k], b = nodes[k + 1];
    if (b <= a) continue;
    const double c = ref.velocity(0.5 * (a + b));
    total += detail::abs_linear_integral(a, b, detail::interpolate(t, y, a) - c,
                                         detail::interpolate(t, y, b) - c);
  }
  return total / (ref.v * (t1 - t0));
}

/// \brief First time the history reaches `level` [same unit as y], linearly interpolated; NaN if
/// never. The arrival time of a front is taken at half its height.
inline double first_crossing(const std::vector<double>& t, const std::vector<double>& y,
                             double level) {
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (y[k] >= level) {
      if (k == 0) return t[0];
      const double f = (level - y[k - 1]) / (y[k] - y[k - 1]);
      return t[k - 1] + f * (t[k] - t[k - 1]);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// \brief The spall signal of a free-surface history: plateau, first minimum after it, pullback.
struct Pullback {
  double plateau = 0;          ///< mean velocity over the middle half of the first pulse [m/s]
  double minimum = 0;          ///< first minimum after the plateau [m/s]
  double time_of_minimum = 0;  ///< [s]
  bool recovered = false;      ///< the velocity rose again after the minimum (a spall signal)
  double pullback() const { return plateau - minimum; }  ///< Delta v_sp [m/s]
};

/// \brief Finds the pullback of a free-surface history (t, v) whose first pulse arrives at t1
/// and lasts tau [s] (from the exact elastic solution of the same geometry).
///
/// Plateau: the mean over [t1 + tau/4, t1 + 3 tau/4], away from the rounded fronts. Minimum:
/// in [t1 + 3 tau/4, t1 + 3 tau/2], the lowest velocity before the history rises again by more
/// than `recovery` [m/s] above it (the spall signal, Dandekar & Bartkowski 2001); without such a
/// rise, the lowest velocity in the window (no spall: the free surface comes to rest until the
/// pulse, ringing in the target, returns after 2 wt/C_l >= 2 tau). The flyer-plate case
/// (examples/flyer_plate/case.hpp) and the 1D reference read their histories with it alike.
inline Pullback find_pullback(const std::vector<double>& t, const std::vector<double>& v, double t1,
                              double tau, double recovery) {
  Pullback p;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t1 + 0.25 * tau && t[k] <= t1 + 0.75 * tau) sum += v[k], ++n;
  p.plateau = n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
  p.minimum = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t1 + 0.75 * tau) continue;
    if (t[k] > t1 + 1.5 * tau) break;
    if (v[k] < p.minimum) {
      p.minimum = v[k];
      p.time_of_minimum = t[k];
    } else if (v[k] > p.minimum + recovery) {
      p.recovered = true;
      break;
    }
  }
  if (!std::isfinite(p.minimum)) p.minimum = std::numeric_limits<double>::quiet_NaN();
  return p;
}

}  // namespace shatter::analysis
