// SPDX-License-Identifier: MIT
#pragma once
#include <cmath>

#include "shatter/core/fields.hpp"
#include "shatter/core/types.hpp"

namespace shatter::sph {

/// \brief No kernel-gradient correction: C_i = I, nothing stored.
struct NoCorrection {
  static constexpr bool enabled = false;
  static constexpr const char* name = "none";
};

/// \brief Randles-Libersky / Bonet-Lok gradient correction (Randles & Libersky 1996, CMAME
/// 139, 375; Bonet & Lok 1999, CMAME 180, 97): C_i = M_i^-T with
/// M_i = sum_j w_ij (x_j - x_i) (x) grad_i W_ij, so sum_j w_ij (x_j - x_i) (x) C_i grad W = I
/// and gradients of linear fields are exact. The weights w_ij = f_ij m_j / rho_i (pseudo-spring
/// factor f_ij, see pair_rates.hpp for why rho_i rather than rho_j).
///
/// A particle whose M_i is singular or badly conditioned (too few, or collinear, intact
/// neighbours: fewer than Dim + 1 points span no Dim-simplex) falls back to C_i = I and is
/// counted; `min_rcond` is the reciprocal condition number below which the fallback applies.
struct RandlesLibersky {
  static constexpr bool enabled = true;
  static constexpr const char* name = "randles-libersky";
  using particle_fields = field::List<field::Correction>;  ///< C_i, symmetric
  double min_rcond = 1e-6;

  /// Returns true and sets C = M^-T when M is invertible enough; else C = I and false.
  template <int Dim, class Real>
  bool invert(const Mat<Dim, Real>& M, Mat<Dim, Real>& C) const {
    // Reciprocal condition estimate from the 1-norms of M and its inverse (exact inverse of a
    // small fixed-size matrix is cheap).
    const Real det = M.determinant();
    const Real scale = M.cwiseAbs().colwise().sum().maxCoeff();
    if (!(std::abs(det) > Real(0)) || !(scale > Real(0))) {
      C.setIdentity();
      return false;
    }
    const Mat<Dim, Real> inv = M.inverse();
    const Real rcond = Real(1) / (scale * inv.cwiseAbs().colwise().sum().maxCoeff());
    if (!(rcond >= Real(min_rcond)) || !inv.allFinite()) {
      C.setIdentity();
      return false;
    }
    C = inv.transpose();
    return true;
  }
};

}  // namespace shatter::sph
