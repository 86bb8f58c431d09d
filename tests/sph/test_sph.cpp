// SPDX-License-Identifier: MIT
// Unit tests of the pair passes: gradient reproduction, conservation of momentum and energy by
// the semi-discrete equations, viscosity closed form, correction fallback.
#include <catch2/catch.hpp>
#include <random>

#include "shatter/kernel/cubic_spline.hpp"
#include "shatter/kernel/wendland_c2.hpp"
#include "shatter/neighbour/brute_force.hpp"
#include "shatter/neighbour/concepts.hpp"
#include "shatter/scene/body.hpp"
#include "shatter/sph/correction.hpp"
#include "shatter/sph/pair_rates.hpp"
#include "shatter/sph/viscosity.hpp"

using namespace shatter;

namespace {

/// A jittered lattice block with uniform density 1000 kg/m^3 and h = h_ratio * spacing.
template <int Dim>
Particles<Dim> block(int n_per_side, double spacing, double h_ratio, double jitter,
                     unsigned seed = 7) {
  scene::Box<Dim> box;
  box.hi = Vec<Dim>::Constant(n_per_side * spacing);
  const auto pts = scene::lattice(box, spacing);
  Particles<Dim> ps;
  ps.resize(pts.size());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ps.x[i] = pts[i];
    for (int d = 0; d < Dim; ++d) ps.x[i][d] += jitter * spacing * u(rng);
    ps.rho[i] = 1000.0 * (1.0 + 0.05 * u(rng));
    ps.m[i] = 1000.0 * std::pow(spacing, Dim);
    ps.h[i] = h_ratio * spacing;
    ps.c[i] = 100.0;
    ps.id[i] = std::uint32_t(i);
  }
  return ps;
}

template <int Dim>
neighbour::PairList pairs_within(const Particles<Dim>& ps, double r) {
  neighbour::PairList pl;
  neighbour::BruteForce<Dim> bf;
  bf.find(std::span<const Vec<Dim>>(ps.x), r, pl, neighbour::detail::AcceptAll{});
  return pl;
}

template <int Dim>
Mat<Dim> test_matrix() {
  Mat<Dim> A;
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) A(a, b) = 0.3 * (a + 1) - 0.7 * b + 0.1 * a * b;
  return A;
}

template <int Dim>
double max_gradient_error(Particles<Dim>& ps, const neighbour::PairList& pl, bool corrected,
                          bool boundary_only_excluded = false, double interior_margin = 0) {
  const Mat<Dim> A = test_matrix<Dim>();
  Vec<Dim> b = Vec<Dim>::Constant(2.5);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i] = A * ps.x[i] + b;
  std::vector<SymMat<Dim>> C;
  std::vector<Mat<Dim>> L;
  if (corrected)
    sph::velocity_gradient_pass<kernel::WendlandC2>(ps, pl, sph::RandlesLibersky{}, C, L);
  else
    sph::velocity_gradient_pass<kernel::WendlandC2>(ps, pl, sph::NoCorrection{}, C, L);
  Vec<Dim> lo = ps.x[0], hi = ps.x[0];
  for (const auto& x : ps.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double err = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    bool interior = true;
    for (int d = 0; d < Dim; ++d)
      interior =
          interior && ps.x[i][d] > lo[d] + interior_margin && ps.x[i][d] < hi[d] - interior_margin;
    if (boundary_only_excluded && !interior) continue;
    err = std::max(err, (L[i] - A).cwiseAbs().maxCoeff() / A.cwiseAbs().maxCoeff());
  }
  return err;
}

template <int Dim>
void check_linear_reproduction() {
  const double dp = 1e-3;
  // Fixed connectivity (immediate neighbours, sqrt(Dim) + 0.05 spacings) and ordinary SPH
  // (support 2h = 2.4 spacings), on a lattice jittered by 20% of a spacing.
  for (double r : {std::sqrt(double(Dim)) + 0.05, 2.4}) {
    // The list is built on the regular lattice (as fixed connectivity is, at t = 0); then the
    // particles move by up to 20% of a spacing.
    auto ps = block<Dim>(Dim == 3 ? 5 : 8, dp, 1.2, 0.0);
    const auto pl = pairs_within(ps, r * dp);
    const auto moved = block<Dim>(Dim == 3 ? 5 : 8, dp, 1.2, 0.2);
    ps.x = moved.x;
    INFO("Dim " << Dim << ", radius " << r << " spacings");
    // Randles-Libersky makes the gradient of a linear field exact everywhere, boundaries too.
    CHECK(max_gradient_error(ps, pl, true) < 1e-11);
    // Without correction the free-surface particles are badly wrong (kernel deficiency), which
    // is what the correction is for.
    CHECK(max_gradient_error(ps, pl, false) > 0.2);
  }
}

}  // namespace

TEST_CASE("Corrected gradients reproduce linear fields exactly in 1D, 2D and 3D", "[sph]") {
  check_linear_reproduction<1>();
  check_linear_reproduction<2>();
  check_linear_reproduction<3>();
}

TEST_CASE("Rigid translation gives zero velocity gradient; rigid rotation zero strain rate",
          "[sph]") {
  auto ps = block<2>(8, 1e-3, 1.2, 0.15);
  const auto pl = pairs_within(ps, 1.5e-3);
  const double omega = 300.0;  // rad/s
  for (std::size_t i = 0; i < ps.size(); ++i)
    ps.v[i] = Vec<2>(4.0 - omega * ps.x[i][1], -1.0 + omega * ps.x[i][0]);
  std::vector<SymMat<2>> C;
  std::vector<Mat<2>> L;
  sph::velocity_gradient_pass<kernel::WendlandC2>(ps, pl, sph::RandlesLibersky{}, C, L);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Mat<2> D = 0.5 * (L[i] + L[i].transpose());
    CHECK(D.cwiseAbs().maxCoeff() < 1e-9 * omega);
    CHECK(L[i](1, 0) == Approx(omega).epsilon(1e-10));
  }
}

namespace {
/// Random stresses and velocities; returns (total momentum rate, total power imbalance) scaled
/// by the sums of their magnitudes, for the force pass with or without correction.
template <int Dim, class Corr>
std::pair<double, double> conservation_residuals(const Corr& corr) {
  auto ps = block<Dim>(Dim == 3 ? 5 : 9, 1e-3, 1.3, 0.2, 11);
  const auto pl = pairs_within(ps, 2.6e-3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    Mat3<double> s;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) s(a, b) = s(b, a) = 1e8 * u(rng);
    ps.S[i] = Particles<Dim>::Stress::from(deviator(s));
    ps.p[i] = 5e7 * u(rng);
    for (int d = 0; d < Dim; ++d) ps.v[i][d] = 10.0 * u(rng);
  }
  std::vector<SymMat<Dim>> C;
  std::vector<Mat<Dim>> L, A;
  sph::velocity_gradient_pass<kernel::CubicSpline>(ps, pl, corr, C, L);
  std::vector<double> de(ps.size());
  sph::force_pass<kernel::CubicSpline>(ps, pl, corr, C, sph::MonaghanViscosity(1.0, 2.0), A,
                                       sph::StoreHeating<double>{de.data()});
  Vec<Dim> mom = Vec<Dim>::Zero(), mom_scale = Vec<Dim>::Zero();
  double power = 0, power_scale = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    mom += ps.m[i] * ps.a[i];
    mom_scale += (ps.m[i] * ps.a[i]).cwiseAbs();
    const double kinetic = ps.m[i] * ps.v[i].dot(ps.a[i]);
    const double internal = ps.m[i] * (ps.stress(i).cwiseProduct(L[i]).sum() / ps.rho[i] + de[i]);
    power += kinetic + internal;
    power_scale += std::abs(kinetic) + std::abs(internal);
  }
  return {mom.cwiseAbs().maxCoeff() / mom_scale.maxCoeff(), std::abs(power) / power_scale};
}
}  // namespace

TEST_CASE("Pair forces conserve momentum and the stress power balances the work, to round-off",
          "[sph]") {
  // Semi-discrete identities of the formulation in pair_rates.hpp (Bonet & Lok 1999):
  // sum_i m_i a_i = 0 and sum_i m_i (v_i . a_i + sigma_i : (grad v)_i / rho_i + de_i) = 0.
  for (auto [m, e] : {conservation_residuals<2>(sph::RandlesLibersky{}),
                      conservation_residuals<2>(sph::NoCorrection{}),
                      conservation_residuals<3>(sph::RandlesLibersky{}),
                      conservation_residuals<1>(sph::RandlesLibersky{})}) {
    CHECK(m < 1e-13);
    CHECK(e < 1e-13);
  }
}

TEST_CASE("Monaghan viscosity: closed form for approaching pairs, zero for receding", "[sph]") {
  const sph::MonaghanViscosity av(1.0, 2.0);
  const double h = 1e-3, c = 5000, rho = 2000, r2 = 1e-6, vx = -1e-3 * 10;  // 10 m/s closing
  const double mu = h * vx / (r2 + 0.01 * h * h);
  CHECK(av.pi(vx, r2, h, c, rho) == Approx((-1.0 * c * mu + 2.0 * mu * mu) / rho));
  CHECK(av.pi(vx, r2, h, c, rho) > 0);
  CHECK(av.pi(-vx, r2, h, c, rho) == 0.0);
  CHECK_THROWS_AS(sph::MonaghanViscosity(-1.0, 1.0), ParameterError);
}

TEST_CASE("Correction falls back to the identity for a particle with collinear neighbours",
          "[sph]") {
  // Three particles on a line in 2D: M_i has rank 1, so no correction exists.
  Particles<2> ps;
  ps.resize(3);
  for (int i = 0; i < 3; ++i) {
    ps.x[i] = Vec<2>(i * 1e-3, 0.0);
    ps.m[i] = 1e-3;
    ps.rho[i] = 1000;
    ps.h[i] = 1.2e-3;
  }
  const auto pl = pairs_within(ps, 1.5e-3);
  std::vector<SymMat<2>> C;
  std::vector<Mat<2>> L;
  const auto fallbacks =
      sph::velocity_gradient_pass<kernel::WendlandC2>(ps, pl, sph::RandlesLibersky{}, C, L);
  CHECK(fallbacks == 3);
  for (const auto& c : C) CHECK(c.matrix() == Mat<2>::Identity());
}
