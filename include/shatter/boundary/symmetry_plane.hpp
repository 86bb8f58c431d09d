// SPDX-License-Identifier: MIT
#pragma once
// Symmetry planes by mirror ghosts, for half (and quarter) models.
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "shatter/boundary/concepts.hpp"
#include "shatter/core/error.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/core/types.hpp"

namespace shatter::boundary {

/// \brief A plane of symmetry: points x with (x - point) . normal >= 0 are the modelled side.
template <int Dim, class Real = double>
struct Plane {
  Vec<Dim, Real> point = Vec<Dim, Real>::Zero();   ///< a point of the plane [m]
  Vec<Dim, Real> normal = Vec<Dim, Real>::Zero();  ///< unit normal towards the modelled side
};

/// \brief Symmetry planes: every particle within reach of a plane gets a mirror ghost on the other
/// side, whose position, velocity, stress, correction, stress factor and damage are the mirror
/// images of its source's (x' = x - 2 ((x - p) . n) n, vectors R v, tensors R T R with
/// R = I - 2 n n^T). The ghosts join the fixed interaction list of t = 0 like real neighbours,
/// so a particle near the plane sums exactly the terms it would sum in the full model; ghosts
/// have no rows of their own and no material update. Normal velocity at the plane is then zero
/// and shear traction vanishes, as on a plane of symmetry (Libersky et al. 1993 use image
/// particles the same way for their boundaries). Several planes (a quarter model) mirror the
/// ghosts of earlier planes too, so corners are filled.
///
/// The ghosts are made once, at t = 0 (solver: after the first re-sort, before the fixed
/// connectivity), which suits bodies on fixed connectivity; a body that rebuilds its list every
/// step is refused near a plane (its neighbours across the plane would change).
template <int Dim, class Real = double>
class SymmetryPlanes {
 public:
  static constexpr bool enabled = true;
  static constexpr const char* name = "symmetry-planes";
  using VecD = Vec<Dim, Real>;
  using MatD = Mat<Dim, Real>;

  /// Adds a plane; the normal is normalised and must not be zero.
  void add(const Plane<Dim, Real>& p) {
    const Real n = p.normal.norm();
    require(n > Real(0), "SymmetryPlanes", "|normal|", double(n), "(0, inf)");
    Plane<Dim, Real> u = p;
    u.normal /= n;
    planes_.push_back(u);
  }
  const std::vector<Plane<Dim, Real>>& planes() const { return planes_; }
  /// Ghosts made: particle owned + k is the mirror of source(k) across plane plane_of(k).
  std::size_t ghosts() const { return source_.size(); }
  std::uint32_t source(std::size_t k) const { return source_[k]; }

  /// \brief Appends the mirror ghosts of every particle closer than reach[body] [m] to a plane
  /// (and of earlier ghosts, for the next planes). `rebuilt[body]`: that body rebuilds its list
  /// every step (refused near a plane). Returns the number of ghosts.
  template <class Flags>
  std::size_t make_ghosts(Particles<Dim, Real>& ps, std::span<const Real> reach,
                          const Flags& rebuilt) {
    owned_ = ps.size();
    source_.clear();
    plane_.clear();
    std::uint32_t next_id = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) next_id = std::max(next_id, ps.id[i] + 1);
    for (std::size_t q = 0; q < planes_.size(); ++q) {
      const auto& pl = planes_[q];
      const std::size_t n = ps.size();  // owned and the ghosts of earlier planes
      for (std::size_t i = 0; i < n; ++i) {
        const Real d = (ps.x[i] - pl.point).dot(pl.normal);
        require(d > Real(0), "SymmetryPlanes",
                "signed distance of a particle from a plane (on the plane or the mirrored side)",
                double(d), "(0, inf) m");
        if (d >= reach[ps.body[i]]) continue;
        require(!rebuilt[ps.body[i]], "SymmetryPlanes",
                "bodies near a plane that rebuild their list every step", 1,
                "(none: give the body fixed connectivity)");
        source_.push_back(std::uint32_t(i));
        plane_.push_back(std::uint16_t(q));
      }
      const std::size_t first = ps.size(), added = source_.size() - (first - owned_);
      ps.resize(first + added);
      for (std::size_t k = first - owned_; k < source_.size(); ++k) {
        const std::size_t g = owned_ + k, i = source_[k];
        ps.body[g] = ps.body[i];
        ps.id[g] = next_id++;
      }
    }
    mirror_kinematics(ps);
    mirror_stress(ps);
    return source_.size();
  }

  /// \brief Ghost x, v, m, h, rho from their sources (after the drift).
  void mirror_kinematics(Particles<Dim, Real>& ps) const {
    for (std::size_t k = 0; k < source_.size(); ++k) {
      const std::size_t g = owned_ + k, i = source_[k];
      const auto& pl = planes_[plane_[k]];
      ps.x[g] = ps.x[i] - Real(2) * (ps.x[i] - pl.point).dot(pl.normal) * pl.normal;
      ps.v[g] = reflect(pl.normal, ps.v[i]);
      ps.m[g] = ps.m[i];
      ps.h[g] = ps.h[i];
      ps.rho[g] = ps.rho[i];
    }
  }

  /// \brief Ghost stress, pressure, density, sound speed, energy (after the material update), and
  /// the mirror images of per-particle tensors the pair passes read: stress factors A and
  /// correction matrices C (pass `nullptr` when the scheme has none), and damage.
  template <class Correction = std::vector<SymMat<Dim, Real>>>
  void mirror_stress(Particles<Dim, Real>& ps, std::vector<MatD>* A = nullptr,
                     Correction* C = nullptr, std::vector<float>* damage = nullptr) const {
    for (std::size_t k = 0; k < source_.size(); ++k) {
      const std::size_t g = owned_ + k, i = source_[k];
      const VecD& n = planes_[plane_[k]].normal;
      Mat3<Real> R = Mat3<Real>::Identity();
      R.template topLeftCorner<Dim, Dim>() -= Real(2) * n * n.transpose();
      ps.S[g] = Particles<Dim, Real>::Stress::from(R * ps.S[i].matrix() * R);
      ps.p[g] = ps.p[i];
      ps.rho[g] = ps.rho[i];  // the material update changed it; pass 2's viscosity reads it
      ps.c[g] = ps.c[i];
      ps.e[g] = ps.e[i];
      const MatD r = R.template topLeftCorner<Dim, Dim>();
      if (A && A->size() == ps.size()) (*A)[g] = r * (*A)[i] * r;
      if (C && C->size() == ps.size()) (*C)[g] = SymMat<Dim, Real>::from(r * (*C)[i].matrix() * r);
      if (damage && damage->size() == ps.size()) (*damage)[g] = (*damage)[i];
    }
  }

  /// \brief Boundary phase: ghost accelerations are the mirror images of their sources' (the
  /// kick then keeps ghost velocities mirrored); the planes add no force of their own.
  Real add_forces(Particles<Dim, Real>& ps, std::span<const Real>, Real) const {
    for (std::size_t k = 0; k < source_.size(); ++k)
      ps.a[owned_ + k] = reflect(planes_[plane_[k]].normal, ps.a[source_[k]]);
    return std::numeric_limits<Real>::infinity();
  }
  /// The planes store no energy and do no work (the reaction of a symmetry plane acts along its
  /// normal where the normal velocity is zero).
  double energy(const Particles<Dim, Real>&, std::span<const Real>) const { return 0.0; }
  double work() const { return 0.0; }

 private:
  static VecD reflect(const VecD& n, const VecD& v) { return v - Real(2) * v.dot(n) * n; }

  std::vector<Plane<Dim, Real>> planes_;
  std::vector<std::uint32_t> source_;
  std::vector<std::uint16_t> plane_;
  std::size_t owned_ = 0;
};

}  // namespace shatter::boundary
