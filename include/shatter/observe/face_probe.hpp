// SPDX-License-Identifier: MIT
#pragma once
// A face probe: the mean normal velocity of a body's outermost layer in a given direction.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/observe/columns.hpp"
#include "shatter/observe/global.hpp"
#include "shatter/observe/particle_ids.hpp"

namespace shatter::observe {

/// \brief Mass-weighted mean velocity along a unit direction n [m/s] of one body's outermost
/// layer in direction n: the particles within half a spacing of the largest x . n of the body
/// at the start, and, if a radius is given, within that lateral distance
/// |(x - c) - ((x - c) . n) n| of a centre point c (default: the centre of the body's bounding
/// box at the start). Recorded every `interval` steps and at the start and end.
///
/// With n = +x and a radius of one spacing this is observe::FreeSurfaceProbe in 2D (the rear face
/// within one spacing of the centre line); in 3D the probe region is a disc, not a square. The
/// particles are chosen at the start by creation id, so re-sorting does not move the probe.
template <int Dim>
class FaceProbe {
 public:
  using VecD = Vec<Dim, double>;

  /// \brief The face of `body` facing `direction` (a unit vector; |n| = 1 within 1e-9),
  /// optionally only within `radius` [m] of the axis through `centre` along n.
  FaceProbe(std::size_t body, const VecD& direction, std::size_t interval = 1,
            std::optional<double> radius = std::nullopt, std::optional<VecD> centre = std::nullopt)
      : body_(body),
        n_(direction),
        interval_(interval ? interval : 1),
        radius_(radius),
        centre_(centre) {
    require(std::abs(direction.norm() - 1.0) <= 1e-9, "FaceProbe", "direction length |n|",
            direction.norm(), "[1 - 1e-9, 1 + 1e-9] (a unit vector)");
    if (radius_) require_positive("FaceProbe", "radius", *radius_, "m");
    if (centre_)
      for (int d = 0; d < Dim; ++d)
        require(std::isfinite((*centre_)[d]), "FaceProbe", std::string("centre ") + axis_name(d),
                (*centre_)[d], "finite", "m");
  }

  template <class Sim>
  void on_start(const Sim& sim) {
    static_assert(Sim::dim == Dim, "FaceProbe<Dim>: the simulation has another dimension");
    const auto& ps = sim.particles();
    require(body_ < sim.bodies().size(), "FaceProbe", "body index", double(body_),
            "[0, number of bodies)");
    const auto& b = sim.bodies()[body_];
    double top = -std::numeric_limits<double>::infinity();
    VecD lo = VecD::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t i = b.begin; i < b.end; ++i) {
      const VecD x = ps.x[i].template cast<double>();
      top = std::max(top, x.dot(n_));
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    top = global_max(sim, top);  // over every rank's part of the body
    for (int d = 0; d < Dim; ++d) lo[d] = global_min(sim, lo[d]), hi[d] = global_max(sim, hi[d]);
    const VecD c = centre_ ? *centre_ : VecD(0.5 * (lo + hi));
    probe_ = ParticleIds{};
    for (std::size_t i = b.begin; i < b.end; ++i) {
      const VecD x = ps.x[i].template cast<double>();
      if (x.dot(n_) < top - 0.5 * double(b.spacing)) continue;
      if (radius_) {
        const VecD r = x - c;
        // The same slack as FreeSurfaceProbe, so rows at exactly the radius are kept.
        if ((r - r.dot(n_) * n_).norm() > *radius_ * 1.0000001) continue;
      }
      probe_.ids.push_back(ps.id[i]);
    }
    require(global_sum(sim, probe_.ids.size()) > 0, "FaceProbe", "probe particles", 0.0,
            "[1, inf) (no particle of the face within the radius)");
    record(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    if (sim.step_count() % interval_ == 0) record(sim);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    if (t_.empty() || t_.back() != double(sim.time())) record(sim);
  }

  const std::vector<double>& time() const { return t_; }
  /// Mean velocity along n [m/s] at each sample.
  const std::vector<double>& velocity() const { return v_; }
  const VecD& direction() const { return n_; }
  /// Number of probe particles.
  std::size_t particles() const { return probe_.ids.size(); }
  /// Their creation ids.
  const std::vector<std::uint32_t>& ids() const { return probe_.ids; }

  /// \brief time_s, normal_velocity_m_per_s.
  Columns columns() const {
    Columns c;
    c.add("time_s", t_);
    c.add("normal_velocity_m_per_s", v_);
    return c;
  }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    const auto& ps = sim.particles();
    double mv = 0, m = 0;
    for (auto i : probe_.indices(sim, "FaceProbe")) {
      mv += double(ps.m[i]) * ps.v[i].template cast<double>().dot(n_);
      m += double(ps.m[i]);
    }
    t_.push_back(double(sim.time()));
    v_.push_back(global_sum(sim, mv) / global_sum(sim, m));
  }

  std::size_t body_;
  VecD n_;
  std::size_t interval_;
  std::optional<double> radius_;
  std::optional<VecD> centre_;
  ParticleIds probe_;
  std::vector<double> t_, v_;

 public:
  template <class Ar>
  void serialize(Ar& ar) {
    ar(probe_, t_, v_);
  }
};

}  // namespace shatter::observe
