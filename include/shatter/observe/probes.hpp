// SPDX-License-Identifier: MIT
#pragma once
// In-memory observers: a free-surface velocity probe and a body's mean velocity.
#include <cmath>
#include <cstdint>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/observe/particle_ids.hpp"

namespace shatter::observe {

/// \brief Mean x-velocity of a body's rear (largest x) face near its centre line: the particles
/// of the last row within one spacing of the body's centre in the other coordinates. The
/// particles are chosen at the start by their creation id, so re-sorting does not move the probe.
class FreeSurfaceProbe {
 public:
  explicit FreeSurfaceProbe(std::size_t body) : body_(body) {}

  template <class Sim>
  void on_start(const Sim& sim) {
    const auto& ps = sim.particles();
    require(body_ < sim.bodies().size(), "FreeSurfaceProbe", "body index", double(body_),
            "[0, number of bodies)");
    const auto& b = sim.bodies()[body_];
    constexpr int dim = Sim::dim;
    double xmax = -1e300;
    Vec<dim, double> lo = Vec<dim, double>::Constant(1e300), hi = -lo;
    for (std::size_t i = b.begin; i < b.end; ++i) {
      xmax = std::max(xmax, double(ps.x[i][0]));
      lo = lo.cwiseMin(ps.x[i].template cast<double>());
      hi = hi.cwiseMax(ps.x[i].template cast<double>());
    }
    const Vec<dim, double> centre = 0.5 * (lo + hi);
    for (std::size_t i = b.begin; i < b.end; ++i) {
      if (double(ps.x[i][0]) < xmax - 0.5 * b.spacing) continue;
      bool near = true;
      for (int d = 1; d < dim; ++d)
        near = near && std::abs(double(ps.x[i][d]) - centre[d]) <= double(b.spacing) * 1.0000001;
      if (near) probe_.ids.push_back(ps.id[i]);
    }
    require(!probe_.ids.empty(), "FreeSurfaceProbe", "probe particles", 0, "[1, inf)");
    record(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    record(sim);
  }

  const std::vector<double>& time() const { return t_; }
  const std::vector<double>& velocity() const { return v_; }
  std::size_t particles() const { return probe_.ids.size(); }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    const auto& ps = sim.particles();
    double mv = 0, m = 0;
    for (auto i : probe_.indices(sim, "FreeSurfaceProbe")) {
      mv += double(ps.m[i]) * double(ps.v[i][0]);
      m += double(ps.m[i]);
    }
    t_.push_back(double(sim.time()));
    v_.push_back(mv / m);
  }

 public:
  template <class Ar>
  void serialize(Ar& ar) {
    ar(probe_, t_, v_);
  }

 private:
  std::size_t body_;
  ParticleIds probe_;
  std::vector<double> t_, v_;
};

/// \brief Mass-weighted mean x-velocity of one body over time [m/s].
class BodyMeanVelocity {
 public:
  explicit BodyMeanVelocity(std::size_t body) : body_(body) {}
  template <class Sim>
  void on_start(const Sim& sim) {
    record(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    record(sim);
  }
  const std::vector<double>& time() const { return t_; }
  const std::vector<double>& velocity() const { return v_; }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    const auto& ps = sim.particles();
    const auto& b = sim.bodies().at(body_);
    double mv = 0, m = 0;
    for (std::size_t i = b.begin; i < b.end; ++i) {
      mv += double(ps.m[i]) * double(ps.v[i][0]);
      m += double(ps.m[i]);
    }
    t_.push_back(double(sim.time()));
    v_.push_back(global_sum(sim, mv) / global_sum(sim, m));
  }

 public:
  template <class Ar>
  void serialize(Ar& ar) {
    ar(t_, v_);
  }

 private:
  std::size_t body_;
  std::vector<double> t_, v_;
};

}  // namespace shatter::observe
