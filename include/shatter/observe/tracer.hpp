// SPDX-License-Identifier: MIT
#pragma once
// A Lagrangian tracer: the history of one material particle.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/observe/columns.hpp"

namespace shatter::observe {

/// \brief Follows the particle nearest a point at the start (optionally of one body) and
/// records, every `interval` steps and at the start and end: time [s], position [m], velocity
/// [m/s], total stress sigma = S - p I [Pa] (tension positive), pressure [Pa] (compression
/// positive) and damage [-].
///
/// The particle is chosen in on_start by its creation id (nearest; ties go to the lower id),
/// so re-sorting does not move the tracer: its index is looked up again whenever the
/// simulation's layout_version() changes. A damage sample costs one damage_field() call,
/// O(N): pick the interval accordingly.
template <int Dim>
class Tracer : public PointHistory<Dim> {
 public:
  using VecD = Vec<Dim, double>;

  /// \brief Traces the particle nearest `point` [m] at the start, among the particles of
  /// `body` if given, recording every `interval` steps (0 is taken as 1).
  explicit Tracer(const VecD& point, std::size_t interval = 1,
                  std::optional<std::size_t> body = std::nullopt)
      : point_(point), interval_(interval ? interval : 1), body_(body) {
    for (int d = 0; d < Dim; ++d)
      require(std::isfinite(point[d]), "Tracer", std::string("point ") + axis_name(d), point[d],
              "finite", "m");
  }

  template <class Sim>
  void on_start(const Sim& sim) {
    static_assert(Sim::dim == Dim, "Tracer<Dim>: the simulation has another dimension");
    const auto& ps = sim.particles();
    std::size_t begin = 0, end = ps.size();
    if (body_) {
      require(*body_ < sim.bodies().size(), "Tracer", "body index", double(*body_),
              "[0, number of bodies)");
      begin = sim.bodies()[*body_].begin;
      end = sim.bodies()[*body_].end;
    }
    require(end > begin, "Tracer", "particles to choose from", 0.0, "[1, inf)");
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = begin; i < end; ++i) {
      const double r2 = (ps.x[i].template cast<double>() - point_).squaredNorm();
      if (r2 < best || (r2 == best && ps.id[i] < id_)) {
        best = r2;
        id_ = ps.id[i];
        index_ = i;
      }
    }
    version_ = sim.layout_version();
    x0_ = ps.x[index_].template cast<double>();
    chosen_ = true;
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

  /// Creation id of the traced particle (valid after on_start).
  std::uint32_t id() const { return id_; }
  /// Its position at the start [m].
  const VecD& initial_position() const { return x0_; }
  /// Position component d [m] at each sample.
  const std::vector<double>& position(int d) const { return x_.at(std::size_t(d)); }

  /// \brief time_s, position_{x,y,z}_m, velocity_{x,y,z}_m_per_s, stress_{xx,yy,zz,xy}_pa
  /// (and xz, yz in 3D), pressure_pa, damage.
  Columns columns() const {
    Columns c;
    c.add("time_s", this->time());
    for (int d = 0; d < Dim; ++d)
      c.add(std::string("position_") + axis_name(d) + "_m", x_[std::size_t(d)]);
    this->add_state_columns(c);
    return c;
  }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    require(chosen_, "Tracer", "samples before on_start", 1.0, "(none: on_start chooses)");
    const auto& ps = sim.particles();
    if (version_ != sim.layout_version() || index_ >= ps.size() || ps.id[index_] != id_) {
      index_ = ps.size();
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.id[i] == id_) {
          index_ = i;
          break;
        }
      require(index_ < ps.size(), "Tracer", "traced particle id", double(id_),
              "ids present in the simulation");
      version_ = sim.layout_version();
    }
    const std::size_t i = index_;
    for (int d = 0; d < Dim; ++d) x_[std::size_t(d)].push_back(double(ps.x[i][d]));
    const double p = double(ps.p[i]);
    const Mat3<double> sigma =
        ps.S[i].matrix().template cast<double>() - p * Mat3<double>::Identity();
    const auto damage = sim.damage_field();
    this->push(double(sim.time()), ps.v[i].template cast<double>(), sigma, p,
               i < damage.size() ? double(damage[i]) : 0.0);
  }

 public:
  template <class Ar>
  void serialize(Ar& ar) {
    PointHistory<Dim>::serialize(ar);
    ar(id_, index_, version_, chosen_, x_);
  }

 private:
  VecD point_;
  std::size_t interval_;
  std::optional<std::size_t> body_;
  std::uint32_t id_ = 0;
  std::size_t index_ = 0, version_ = 0;
  bool chosen_ = false;
  VecD x0_ = VecD::Zero();
  std::array<std::vector<double>, Dim> x_;
};

}  // namespace shatter::observe
