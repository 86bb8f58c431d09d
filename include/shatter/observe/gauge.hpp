// SPDX-License-Identifier: MIT
#pragma once
// An Eulerian gauge: the SPH-interpolated state at a fixed point in space.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/observe/columns.hpp"

namespace shatter::observe {

/// \brief Records, every `interval` steps and at the start and end, the state at a fixed
/// point x [m] interpolated from the particles with the scheme's kernel: the SPH summation
/// interpolant (Monaghan 1992, ARA&A 30, 543, section 2) divided by the kernel sum, i.e. the
/// Shepard-normalised kernel of Randles & Libersky 1996 (CMAME 139, 375):
///
///   A(x) = sum_j (m_j / rho_j) A_j W(|x - x_j|, h_j) / sum_j (m_j / rho_j) W(|x - x_j|, h_j)
///
/// for A = velocity [m/s], total stress sigma = S - p I [Pa] (tension positive), pressure [Pa]
/// (compression positive) and damage [-]. The normalisation makes a constant field exact,
/// also near a free surface where the kernel is cut off; a linear field a + B x comes out as
/// a + B xbar, xbar the weighted centroid of the neighbours, so it is exact where the
/// neighbours lie symmetric about x and first-order accurate next to an edge.
///
/// The particles within the kernel support (support * h_j) are found by a brute-force pass,
/// O(N) per sample (the gauge samples at an interval, the step is O(N) anyway). With no
/// particle within reach (the gauge is outside the material, or a fragment flew off) the
/// sample is NaN and valid() is 0 for it; nothing throws.
template <int Dim>
class Gauge : public PointHistory<Dim> {
 public:
  using VecD = Vec<Dim, double>;

  /// \brief A gauge at `point` [m], sampled every `interval` steps (0 is taken as 1), from
  /// all particles or only from those of `body`.
  explicit Gauge(const VecD& point, std::size_t interval = 1,
                 std::optional<std::size_t> body = std::nullopt)
      : point_(point), interval_(interval ? interval : 1), body_(body) {
    for (int d = 0; d < Dim; ++d)
      require(std::isfinite(point[d]), "Gauge", std::string("point ") + axis_name(d), point[d],
              "finite", "m");
  }

  template <class Sim>
  void on_start(const Sim& sim) {
    static_assert(Sim::dim == Dim, "Gauge<Dim>: the simulation has another dimension");
    if (body_)
      require(*body_ < sim.bodies().size(), "Gauge", "body index", double(*body_),
              "[0, number of bodies)");
    record(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    if (sim.step_count() % interval_ == 0) record(sim);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    if (this->time().empty() || this->time().back() != double(sim.time())) record(sim);
  }

  const VecD& point() const { return point_; }
  /// 1 where some particle was within reach, 0 where the sample is NaN.
  const std::vector<std::uint8_t>& valid() const { return valid_; }
  /// Number of particles within reach at each sample.
  const std::vector<std::size_t>& neighbours() const { return count_; }

  /// \brief time_s, valid, velocity_{x,y,z}_m_per_s, stress_{xx,yy,zz,xy}_pa (and xz, yz in
  /// 3D), pressure_pa, damage.
  Columns columns() const {
    Columns c;
    c.add("time_s", this->time());
    c.add("valid", std::vector<double>(valid_.begin(), valid_.end()));
    this->add_state_columns(c);
    return c;
  }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    using Kernel = typename Sim::Kernel;
    const auto& ps = sim.particles();
    using Real = std::remove_cvref_t<decltype(ps.h[0])>;
    std::size_t begin = 0, end = ps.size();
    if (body_) {
      const auto& b = sim.bodies().at(*body_);
      begin = b.begin;
      end = b.end;
    }
    const auto damage = sim.damage_field();
    double wsum = 0, p = 0, dmg = 0;
    VecD v = VecD::Zero();
    Mat3<double> sigma = Mat3<double>::Zero();
    std::size_t count = 0;
    for (std::size_t j = begin; j < end; ++j) {
      const double h = double(ps.h[j]);
      const double r = (ps.x[j].template cast<double>() - point_).norm();
      if (!(r < double(Kernel::support) * h)) continue;
      const double w =
          double(ps.m[j]) / double(ps.rho[j]) * double(Kernel::template W<Dim>(Real(r), ps.h[j]));
      if (!(w > 0)) continue;
      ++count;
      wsum += w;
      const double pj = double(ps.p[j]);
      v += w * ps.v[j].template cast<double>();
      sigma += w * (ps.S[j].matrix().template cast<double>() - pj * Mat3<double>::Identity());
      p += w * pj;
      dmg += w * (j < damage.size() ? double(damage[j]) : 0.0);
    }
    if (count == 0) {
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      this->push(double(sim.time()), VecD::Constant(nan), Mat3<double>::Constant(nan), nan, nan);
    } else {
      this->push(double(sim.time()), v / wsum, sigma / wsum, p / wsum, dmg / wsum);
    }
    valid_.push_back(count ? 1 : 0);
    count_.push_back(count);
  }

 public:
  template <class Ar>
  void serialize(Ar& ar) {
    PointHistory<Dim>::serialize(ar);
    ar(valid_, count_);
  }

 private:
  VecD point_;
  std::size_t interval_;
  std::optional<std::size_t> body_;
  std::vector<std::uint8_t> valid_;
  std::vector<std::size_t> count_;
};

}  // namespace shatter::observe
