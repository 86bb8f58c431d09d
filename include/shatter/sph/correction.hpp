// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Eigenvalues>
#include <algorithm>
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
/// M_i is symmetric positive semi-definite (grad_i W_ij = (W'/r) x_ij with W' <= 0). When its
/// eigenvalues lambda_k are all at least lambda_max / `max_condition`, C_i is the exact inverse.
/// A particle left with few or nearly collinear intact springs has a small lambda_min, and the
/// exact inverse would amplify its neighbours' noise by up to 1/lambda_min; such a particle
/// gets a spectral floor instead,
///   C_i = V diag(1 / max(lambda_k, lambda_max / max_condition)) V^T,
/// which equals the exact inverse at the threshold (C is continuous in M) and is bounded,
/// |C_i| <= max_condition / lambda_max. Every kernel gradient g_ij is a combination of the x_ij
/// that span the range of M_i, so C_i g_ij stays bounded too and its component along a
/// direction the springs do not see goes to 0 with that direction's eigenvalue: the particle
/// measures no gradient where it has no information, instead of an amplified one. (This is a
/// floor on the spectrum, not Tikhonov's sigma / (sigma^2 + lambda^2), so that nothing changes
/// above the threshold.)
///
/// `max_condition` = 100: a lattice particle has condition number 1 inside and at most about 2
/// on a free surface, edge or corner (measured in tests/sph: 1.7 in 2D, 2.1 in 3D, fixed
/// connectivity or ordinary SPH), and a jittered or mildly strained one a few, so every
/// particle of an intact body keeps the exact inverse; a pair of springs at angle theta has
/// condition (1 + cos theta) / (1 - cos theta), so the floor applies below theta = 11.4 deg
/// (0.199 rad), where the exact inverse's gain 1/sin theta would be above 5.
///
/// `min_neighbours` = 2 (from 2D on): with one interacting neighbour M_i has rank 1 and the
/// correction carries no information across the spring, so C_i = I. In 1D a single neighbour
/// spans the line (the end of a chain), so the rule does not apply there. M_i = 0, a
/// non-positive lambda_max or a non-finite entry also give C_i = I.
///
/// `invert` returns false (counted by the driver as a correction fallback) for both the floored
/// and the identity cases.
struct RandlesLibersky {
  static constexpr bool enabled = true;
  static constexpr const char* name = "randles-libersky";
  using particle_fields = field::List<field::Correction>;  ///< C_i, symmetric
  double max_condition = 100.0;
  int min_neighbours = 2;

  /// \brief C = M^-T when M is well conditioned (returns true); else the floored inverse or the
  /// identity (returns false). \param neighbours the number of pairs with w_ij > 0 in M.
  template <int Dim, class Real>
  bool invert(const Mat<Dim, Real>& M, int neighbours, Mat<Dim, Real>& C) const {
    if ((Dim > 1 && neighbours < min_neighbours) || !M.allFinite()) {
      C.setIdentity();
      return false;
    }
    const Real kappa = Real(max_condition);
    if constexpr (Dim == 1) {
      if (!(M(0, 0) > Real(0))) {
        C.setIdentity();
        return false;
      }
      C = M.inverse().transpose();
      return true;
    } else {
      // Cheap sufficient test first (every interior and surface particle takes it): all
      // eigenvalues positive and lambda_min / lambda_max >= det / tr^2 (2D), >= 4 det / tr^3
      // (3D, from lambda_max <= tr and lambda_mid lambda_max <= tr^2 / 4).
      const Real tr = M.trace(), det = M.determinant();
      bool well = false;
      if constexpr (Dim == 2) {
        well = tr > Real(0) && det > Real(0) && kappa * det >= tr * tr;
      } else {
        const Real i2 = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) + M(0, 0) * M(2, 2) -
                        M(0, 2) * M(2, 0) + M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
        well =
            tr > Real(0) && i2 > Real(0) && det > Real(0) && Real(4) * kappa * det >= tr * tr * tr;
      }
      Eigen::SelfAdjointEigenSolver<Mat<Dim, Real>> es;
      if (!well) {
        es.computeDirect(M, Eigen::EigenvaluesOnly);
        const auto& lam = es.eigenvalues();  // ascending
        const Real lmax = lam[Dim - 1];
        if (!(lmax > Real(0)) || !std::isfinite(lmax)) {
          C.setIdentity();
          return false;
        }
        well = lam[0] >= lmax / kappa;
      }
      if (well) {
        const Mat<Dim, Real> inv = M.inverse();
        if (inv.allFinite()) {
          C = inv.transpose();
          return true;
        }
      }
      es.computeDirect(M, Eigen::ComputeEigenvectors);
      const auto& lam = es.eigenvalues();
      const Real lmax = lam[Dim - 1];
      if (!(lmax > Real(0)) || !std::isfinite(lmax)) {
        C.setIdentity();
        return false;
      }
      const Real floor = lmax / kappa;
      Vec<Dim, Real> inv_lam;
      for (int k = 0; k < Dim; ++k) inv_lam[k] = Real(1) / std::max(lam[k], floor);
      const auto& V = es.eigenvectors();
      C = V * inv_lam.asDiagonal() * V.transpose();
      return false;
    }
  }
};

}  // namespace shatter::sph
