// SPDX-License-Identifier: MIT
#pragma once
// Body descriptions and the lattices that fill them.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/scene/shape.hpp"  // Box, Shape
#include "shatter/sph/interaction.hpp"

namespace shatter::scene {

/// \brief A body: geometry (a box, or a shape when one is set), lattice spacing, smoothing length
/// ratio and initial velocity. The material is passed beside it when the body is added to a
/// simulation.
template <int Dim, class Real = double>
struct Body {
  std::string name = "body";
  Box<Dim, Real> box;
  std::optional<Shape<Dim, Real>> shape;             ///< when set, used instead of box
  Real spacing = 0;                                  ///< lattice spacing [m]
  Real h_ratio = 1.2;                                ///< smoothing length / spacing
  Vec<Dim, Real> velocity = Vec<Dim, Real>::Zero();  ///< initial velocity [m/s]
  /// Interaction list: the scheme's, or with sph::PerBody fixed connectivity (a ceramic that
  /// keeps its neighbours, pseudo-springs) or all neighbours (a metal that flows past 2h).
  sph::ListKind interaction = sph::ListKind::scheme;

  /// The particle positions [m]: the lattice filling the shape when one is set, else the box.
  std::vector<Vec<Dim, Real>> points() const;
};

/// \brief A box-shaped body from its corners [m], lattice spacing [m] and velocity [m/s].
template <int Dim, class Real = double>
Body<Dim, Real> box_body(
    std::string name, const std::type_identity_t<Vec<Dim, Real>>& lo,
    const std::type_identity_t<Vec<Dim, Real>>& hi, std::type_identity_t<Real> spacing,
    const std::type_identity_t<Vec<Dim, Real>>& velocity = Vec<Dim, Real>::Zero()) {
  Body<Dim, Real> b;
  b.name = std::move(name);
  b.box = {lo, hi};
  b.spacing = spacing;
  b.velocity = velocity;
  return b;
}

/// \brief Centres of a square/cubic lattice filling the box: lo + (k + 1/2) spacing. The box
/// extent is rounded to a whole number of spacings (nearest), so a box of thickness w holds
/// round(w / spacing) rows and its outer particle faces lie on lo and lo + rows * spacing.
template <int Dim, class Real>
std::vector<Vec<Dim, Real>> lattice(const Box<Dim, Real>& box, Real spacing,
                                    const std::string& name = "body") {
  require_positive(name, "spacing", spacing, "m");
  std::array<long, 3> n{1, 1, 1};
  for (int d = 0; d < Dim; ++d) {
    const Real ext = box.hi[d] - box.lo[d];
    require_positive(name, "box extent along axis " + std::to_string(d), ext, "m");
    n[d] = std::lround(ext / spacing);
    require(n[d] >= 1, name, "particles along axis " + std::to_string(d), double(n[d]),
            "[1, inf) (box thinner than half a spacing)");
  }
  const double total = double(n[0]) * double(n[1]) * double(n[2]);
  require(total <= 2e9, name, "particle count", total, "[1, 2e9]");
  std::vector<Vec<Dim, Real>> pts;
  pts.reserve(static_cast<std::size_t>(total));
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const std::array<long, 3> idx{i, j, k};
        Vec<Dim, Real> p;
        for (int d = 0; d < Dim; ++d) p[d] = box.lo[d] + (Real(idx[d]) + Real(0.5)) * spacing;
        pts.push_back(p);
      }
  return pts;
}

template <int Dim, class Real>
std::vector<Vec<Dim, Real>> Body<Dim, Real>::points() const {
  return shape ? lattice(*shape, spacing, name) : lattice(box, spacing, name);
}

}  // namespace shatter::scene
