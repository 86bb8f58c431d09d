// SPDX-License-Identifier: MIT
#pragma once
// Artificial stress against the tensile instability of all-neighbour SPH (Monaghan 2000, J.
// Comput. Phys. 159, 290; Gray, Monaghan & Swift 2001, CMAME 190, 6641, eqs. 4.7-4.14). Where
// a principal stress is tensile, a pair of particles on a lattice attracts the more the closer
// it comes (Swegle et al. 1995: unstable where W'' sigma > 0), and particles clump into pairs.
// Gray et al. add to the pair's sigma_i / rho_i^2 + sigma_j / rho_j^2 a repulsive stress
//   R_ij f_ij^n,  R_ij = R_i + R_j,  f_ij = W(r_ij, h_ij) / W(dp, h_ij),
// dp the initial particle spacing, n = 4, with R_i from the principal stresses sigma'_k of
// particle i (its principal frame in the plane of the pair forces):
//   R'_k = -epsilon sigma'_k / rho_i^2 where sigma'_k > 0, else 0,    epsilon = 0.3,
// rotated back, R_i = sum_k R'_k e_k e_k^T. f_ij^n is 1 at the lattice spacing and grows as a
// pair closes (the kernel's value, not its slope), so the repulsion takes over from the
// attraction it counters where the pair clumps, and fades for pairs at or beyond dp. Compression
// gives R = 0: a body in compression is untouched, bit for bit.
//
// Pair force and heating, as the stress term's (sph/pair_rates.hpp: tension positive, grad_i
// W_ij = s x_ij, fm = f_ij m_j):
//   dv_i/dt += fm f_ij^n R_ij grad_i W_ij,    de_i/dt -= 1/2 fm f_ij^n v_ij . R_ij grad_i W_ij,
// antisymmetric in i and j (R_ij, f_ij symmetric): momentum conserved to round-off, and the
// heating is exactly the work the force takes from the kinetic energy (total energy conserved
// by the semi-discrete equations). It is no dissipation (either sign): the driver's viscous
// heat does not count it. Without the kernel-gradient correction (a pair repulsion, as
// published). In r-z the masses carry the weight r: f |m_j| over the pair's mean |weight|, as
// the hourglass term (formulation/axisymmetric.hpp); the principal frame is that of the (r, z)
// block, the hoop direction takes none (the pair forces lie in the plane).
//
// f_ij is measured against the initial spacing, so epsilon = 0.3 assumes a lattice near it. A
// body compressed by large plastic strain has its rows closer than dp along the compression
// (s exp(-eps_p)) while its area per particle is kept, and f^n there is large for every row
// pair: the 42CrMo4 Taylor bar's face (eps_p 0.5-1.9) has its nearest neighbours at 0.35-0.56
// dp, f^4 = 14-32, and at 0.3 the bar runs away; it takes epsilon = 0.03
// (examples/taylor_bar/case.hpp, TaylorConfig::artificial_stress_epsilon).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <Eigen/Eigenvalues>

#include "shatter/core/error.hpp"
#include "shatter/core/fields.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/core/types.hpp"
#include "shatter/formulation/cartesian.hpp"

namespace shatter::sph {

/// \brief No artificial stress: nothing stored, no term.
struct NoArtificialStress {
  static constexpr bool enabled = false;
  static constexpr const char* name = "none";
};

/// \brief Gray, Monaghan & Swift's (2001) artificial stress (see the top of this file) on the
/// bodies with an all-neighbour list (sph::AllNeighbours, or sph::PerBody's rebuilt bodies).
/// epsilon = 0.3 and n = 4 are the published values for elastic solids in tension.
struct ArtificialStress {
  static constexpr bool enabled = true;
  static constexpr const char* name = "artificial-stress";
  /// R_i per particle [m^5/(kg s^2)], the unit of sigma / rho^2.
  using particle_fields = field::List<field::ArtificialStress>;
  double epsilon = 0.3;  ///< [-]
  int n = 4;             ///< exponent of f_ij [-]

  ArtificialStress() = default;
  ArtificialStress(double eps, int exponent) : epsilon(eps), n(exponent) {
    require(eps >= 0 && eps <= 1, "ArtificialStress", "epsilon", eps, "[0, 1]");
    require(exponent >= 1 && exponent <= 16, "ArtificialStress", "n", exponent, "[1, 16]");
  }
};

/// \brief R_i (see the top of this file) from particle i's stress sigma (the Dim x Dim block,
/// Cauchy, tension positive [Pa]) and density rho [kg/m^3]: -epsilon / rho^2 times the tensile
/// principal stresses, in their principal frame [m^5/(kg s^2)]. 2D: Gray et al.'s rotation,
/// tan 2 theta = 2 sigma_xy / (sigma_xx - sigma_yy); 3D: the symmetric eigenproblem.
template <int Dim, class Real>
Mat<Dim, Real> artificial_stress(const Mat<Dim, Real>& sigma, Real rho, Real epsilon) {
  const Real k = -epsilon / (rho * rho);
  const auto part = [k](Real s) { return s > Real(0) ? k * s : Real(0); };
  if constexpr (Dim == 1) {
    Mat<1, Real> R;
    R(0, 0) = part(sigma(0, 0));
    return R;
  } else if constexpr (Dim == 2) {
    const Real a = sigma(0, 0), d = sigma(1, 1), b = Real(0.5) * (sigma(0, 1) + sigma(1, 0));
    const Real theta = Real(0.5) * std::atan2(Real(2) * b, a - d);
    const Real c = std::cos(theta), s = std::sin(theta);
    const Real c2 = c * c, s2 = s * s, cs = c * s;
    const Real r1 = part(c2 * a + Real(2) * cs * b + s2 * d);  // along (c, s)
    const Real r2 = part(s2 * a - Real(2) * cs * b + c2 * d);  // along (-s, c)
    Mat<2, Real> R;
    R(0, 0) = c2 * r1 + s2 * r2;
    R(1, 1) = s2 * r1 + c2 * r2;
    R(0, 1) = R(1, 0) = cs * (r1 - r2);
    return R;
  } else {
    Eigen::SelfAdjointEigenSolver<Mat<3, Real>> es;
    es.computeDirect(Mat<3, Real>(Real(0.5) * (sigma + sigma.transpose())));
    Vec<3, Real> r;
    for (int q = 0; q < 3; ++q) r[q] = part(es.eigenvalues()[q]);
    return es.eigenvectors() * r.asDiagonal() * es.eigenvectors().transpose();
  }
}

/// \brief The artificial-stress pair term of i and j as pass 2 fuses it (force_pair_pass's
/// `Extra`, see the top of this file): adds the pair's acceleration [m/s^2] to `acc` and its
/// heating rate [W/kg] to `q` and to the row's `Local` sum, which finish() returns (the share
/// the viscous heat does not count). R holds R_i for every particle a row reaches (ghosts
/// included); spacing the initial spacing dp of each body [m], read at row i's body (the lists
/// hold pairs of one body); K the kernel, F the formulation.
template <class K, class F, int Dim, class Real>
struct ArtificialStressTerm {
  static constexpr bool enabled = true;
  const Mat<Dim, Real>* R = nullptr;
  const Real* spacing = nullptr;
  int n = 4;
  struct Local {
    Real total = 0;
  };
  void operator()(const Particles<Dim, Real>& ps, std::size_t i, std::uint32_t j, Real f,
                  const Vec<Dim, Real>& vi, const Vec<Dim, Real>& xij, Real r, Real hij, Real s,
                  Vec<Dim, Real>& acc, Real& q, Local& local) const {
    using V = Vec<Dim, Real>;
    const Real dp = spacing[ps.body[i]];
    const Real w = K::template W<Dim>(r, hij) / K::template W<Dim>(dp, hij);
    Real fn = w;
    for (int k = 1; k < n; ++k) fn *= w;
    Real fm = f * ps.m[j];
    if constexpr (!std::is_same_v<F, formulation::Cartesian>)
      fm = f * std::abs(ps.m[j]) /
           (Real(0.5) * (std::abs(F::weight(ps.x[i])) + std::abs(F::weight(ps.x[j]))));
    const V Rg = (fm * fn) * ((R[i] + R[j]) * (s * xij));
    acc.noalias() += Rg;
    const Real rate = Real(-0.5) * (vi - ps.v[j]).dot(Rg);
    q += rate;
    local.total += rate;
  }
  Real finish(std::size_t /*i*/, const Local& local) const { return local.total; }
};

}  // namespace shatter::sph
