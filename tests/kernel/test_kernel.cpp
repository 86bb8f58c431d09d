// SPDX-License-Identifier: MIT
// Kernel module: normalisation, zero mean gradient, second moments, gradient against finite
// differences, compact support, shape. Every kernel in 1, 2 and 3 dimensions, one TU.
//
// Sources of the closed forms the kernels implement (the tests below do not reuse the headers'
// constants: they integrate the kernels and compare with values derived independently):
// - cubic B-spline M4: Monaghan & Lattanzio 1985, A&A 149, 135;
// - Wendland C2 and C4: Wendland 1995, Adv. Comput. Math. 4, 389; normalisations in 1, 2, 3D
//   from Dehnen & Aly 2012, MNRAS 425, 1068, Table 1 (support H = 2h here).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "shatter/kernel/concepts.hpp"
#include "shatter/kernel/cubic_spline.hpp"
#include "shatter/kernel/wendland_c2.hpp"
#include "shatter/kernel/wendland_c4.hpp"

namespace {

using shatter::kernel::CubicSpline;
using shatter::kernel::WendlandC2;
using shatter::kernel::WendlandC4;

template <class K, int D>
struct Case {
  using Kernel = K;
  static constexpr int dim = D;
};
using Cubic1 = Case<CubicSpline, 1>;
using Cubic2 = Case<CubicSpline, 2>;
using Cubic3 = Case<CubicSpline, 3>;
using C2_1 = Case<WendlandC2, 1>;
using C2_2 = Case<WendlandC2, 2>;
using C2_3 = Case<WendlandC2, 3>;
using C4_1 = Case<WendlandC4, 1>;
using C4_2 = Case<WendlandC4, 2>;
using C4_3 = Case<WendlandC4, 3>;

#define SHATTER_ALL_KERNEL_CASES Cubic1, Cubic2, Cubic3, C2_1, C2_2, C2_3, C4_1, C4_2, C4_3

/// Second moment m2 = (1/d) \int r^2 W dV / h^2, per Cartesian component, derived by exact
/// integration of the published profiles (sympy, rational arithmetic):
///   m2 = [\int_0^2 q^{d+1} w(q) dq] / [d \int_0^2 q^{d-1} w(q) dq]   (the sphere area cancels).
/// Cubic spline 1D by hand: \int_0^1 q^2 (1 - 3q^2/2 + 3q^3/4) dq = 1/3 - 3/10 + 1/8 = 19/120,
/// \int_1^2 q^2 (2-q)^3/4 dq = (1/4) \int_0^1 (2-u)^2 u^3 du = (1/4)(1 - 4/5 + 1/6) = 11/120;
/// times 2 sigma_1 h = 4/3: m2 = (4/3)(30/120) = 1/3. Cross-check: M4 is the convolution of four
/// unit boxes of width h, each of variance h^2/12, so its variance is 4 h^2/12 = h^2/3.
template <class C>
constexpr double expected_m2() {
  using K = typename C::Kernel;
  constexpr int d = C::dim;
  constexpr std::array<double, 3> cubic{1.0 / 3.0, 31.0 / 98.0, 3.0 / 10.0};
  constexpr std::array<double, 3> c2{8.0 / 21.0, 5.0 / 18.0, 4.0 / 15.0};
  constexpr std::array<double, 3> c4{4.0 / 15.0, 7.0 / 33.0, 8.0 / 39.0};
  if constexpr (std::is_same_v<K, CubicSpline>)
    return cubic[d - 1];
  else if constexpr (std::is_same_v<K, WendlandC2>)
    return c2[d - 1];
  else
    return c4[d - 1];
}

/// Gauss-Legendre nodes and weights on [-1, 1] by Newton iteration on P_n (n = 12: exact for
/// polynomials of degree <= 23; the integrands below are piecewise polynomials of degree <= 12).
struct GaussLegendre {
  static constexpr int n = 12;
  std::array<double, n> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
      double dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

/// Area of the unit sphere in d dimensions (2 points, circumference, sphere).
template <int Dim>
constexpr double sphere_area() {
  if constexpr (Dim == 1)
    return 2.0;
  else if constexpr (Dim == 2)
    return 2.0 * std::numbers::pi;
  else
    return 4.0 * std::numbers::pi;
}

/// \int f(r) dV over a ball of radius support*h for radial f, split at the cubic spline's knot
/// r = h (harmless for the Wendland kernels, which are one polynomial piece).
template <int Dim, class F>
double radial_integral(F&& f, double h, double support) {
  static const GaussLegendre gl;
  double sum = 0;
  const std::array<double, 3> knots{0.0, h, support * h};
  for (int p = 0; p < 2; ++p) {
    const double a = knots[p], b = knots[p + 1], mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int i = 0; i < GaussLegendre::n; ++i) {
      const double r = mid + half * gl.x[i];
      sum += half * gl.w[i] * f(r) * std::pow(r, Dim - 1);
    }
  }
  return sphere_area<Dim>() * sum;
}

constexpr std::array<double, 3> smoothing_lengths{1.0, 0.37, 2.5e-4};

}  // namespace

TEMPLATE_TEST_CASE("kernel is normalised (radial Gauss-Legendre quadrature)", "[kernel]",
                   SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  for (const double h : smoothing_lengths) {
    CAPTURE(K::name, d, h);
    const double norm =
        radial_integral<d>([&](double r) { return K::template W<d>(r, h); }, h, K::support);
    // The quadrature is exact for these polynomial pieces; what is left is round-off of a sum of
    // ~24 terms of size O(1): 1e-13 is ~500 ulp.
    CHECK(std::abs(norm - 1.0) < 1e-13);
  }
}

TEMPLATE_TEST_CASE("kernel second moment matches the closed form (radial quadrature)", "[kernel]",
                   SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  for (const double h : smoothing_lengths) {
    CAPTURE(K::name, d, h);
    // \int x_a x_b W dV = delta_ab (1/d) \int r^2 W dV by symmetry.
    const double m2 = radial_integral<d>([&](double r) { return r * r * K::template W<d>(r, h); },
                                         h, K::support) /
                      d / (h * h);
    CHECK(std::abs(m2 - expected_m2<TestType>()) < 1e-13);  // exact quadrature; round-off only
  }
}

// A genuine Cartesian quadrature: the lattice sum sum_x f(x) dx^d on a grid of spacing dx = h/n,
// shifted by a non-symmetric fraction of a cell so that no symmetry cancels the odd moments
// exactly. These kernels are polynomials in r = |x|; odd powers of r are non-smooth at the origin
// (and at the support edge and the spline knot derivatives jump), so the lattice sum converges
// algebraically, not spectrally. Observed, halving dx from h/24 to h/48 (|error| at n = 48):
//   norm and second moments: Wendland C2 dx^4 / dx^5 / dx^6 in 1D / 2D / 3D (1.5e-9 / 1.6e-12 /
//   4.8e-13), Wendland C4 dx^6 / dx^7 / dx^8 (3e-13 / 3e-15 / 4e-13), cubic spline exact in 1D
//   (B-spline partition of unity), ~1e-11 in 2D/3D;
//   gradient (relative to sum |grad W| dx^d): one order lower, worst 5.5e-7 (Wendland C2 1D),
//   <= 1e-8 in 2D and <= 2e-10 in 3D.
// Tolerances: 1e-8 on the moments and 2e-6 on the gradient in 1D, 5e-8 in 2D/3D, a margin of
// >= 3 over the worst case; a wrong normalisation, a missing factor of h or a sign error in dW
// gives an O(1) error.
TEMPLATE_TEST_CASE("kernel moments by Cartesian lattice quadrature", "[kernel][cartesian]",
                   SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  const double h = 0.7;
  const int n = 48;
  const double dx = h / n, cell = std::pow(dx, d), rmax = K::support * h;
  const std::array<double, 3> shift{0.31, 0.17, 0.43};
  const int m = static_cast<int>(std::ceil(rmax / dx)) + 1;

  double sum_w = 0;
  std::array<double, 3> sum_grad{0, 0, 0};
  std::array<std::array<double, 3>, 3> sum_xx{};
  double grad_scale = 0;  // sum of |grad W| dx^d, to make the gradient check relative
  std::array<int, 3> i{0, 0, 0};
  const int lo = -m, hi = m;
  for (i[2] = (d > 2 ? lo : 0); i[2] <= (d > 2 ? hi : 0); ++i[2])
    for (i[1] = (d > 1 ? lo : 0); i[1] <= (d > 1 ? hi : 0); ++i[1])
      for (i[0] = lo; i[0] <= hi; ++i[0]) {
        std::array<double, 3> x{0, 0, 0};
        double r2 = 0;
        for (int a = 0; a < d; ++a) {
          x[a] = (i[a] + shift[a]) * dx;
          r2 += x[a] * x[a];
        }
        const double r = std::sqrt(r2);
        if (r >= rmax) continue;
        const double w = K::template W<d>(r, h), dw = K::template dW<d>(r, h);
        sum_w += w * cell;
        grad_scale += std::abs(dw) * cell;
        for (int a = 0; a < d; ++a) {
          sum_grad[a] += dw * x[a] / r * cell;
          for (int b = 0; b < d; ++b) sum_xx[a][b] += x[a] * x[b] * w * cell;
        }
      }
  CAPTURE(K::name, d, sum_w - 1.0);
  CHECK(std::abs(sum_w - 1.0) < 1e-8);
  const double grad_tol = d == 1 ? 2e-6 : 5e-8;
  for (int a = 0; a < d; ++a) {
    CAPTURE(a, sum_grad[a] / grad_scale);
    CHECK(std::abs(sum_grad[a]) < grad_tol * grad_scale);
    for (int b = 0; b < d; ++b) {
      const double expect = a == b ? expected_m2<TestType>() : 0.0;
      CAPTURE(b, sum_xx[a][b] / (h * h));
      CHECK(std::abs(sum_xx[a][b] / (h * h) - expect) < 1e-8);
    }
  }
}

TEMPLATE_TEST_CASE("kernel gradient is zero on average (radial check of the divergence theorem)",
                   "[kernel]", SHATTER_ALL_KERNEL_CASES) {
  // \int grad W dV = 0 component-wise is a symmetry identity (checked on the shifted lattice
  // above). Its radial content is \int dW/dr dr = W(support h) - W(0) = -W(0): a check that
  // dW is the derivative of W everywhere, knots included, to quadrature accuracy.
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  const double h = 0.37;
  static const GaussLegendre gl;
  double sum = 0;
  const std::array<double, 3> knots{0.0, h, K::support * h};
  for (int p = 0; p < 2; ++p) {
    const double a = knots[p], b = knots[p + 1], mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int k = 0; k < GaussLegendre::n; ++k)
      sum += half * gl.w[k] * K::template dW<d>(mid + half * gl.x[k], h);
  }
  const double w0 = K::template W<d>(0.0, h);
  CAPTURE(K::name, d);
  CHECK(std::abs(sum + w0) < 1e-13 * w0);
}

TEMPLATE_TEST_CASE("kernel gradient agrees with central finite differences", "[kernel]",
                   SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  for (const double h : {1.0, 0.37}) {
    const double delta = 1e-5 * h;
    // Central difference error: truncation delta^2/6 |W'''| ~ 1e-10 W(0)/h (|W'''| is O(10) W(0)
    // / h^3 for these kernels) plus round-off ~ eps W(0)/delta ~ 1e-11 W(0)/h. Tolerance
    // 1e-8 W(0)/h leaves a margin of 100 and is still ~1e-7 of the gradient's peak.
    const double scale = K::template W<d>(0.0, h) / h;
    const int samples = 997;  // odd, so the sample points miss the knot q = 1 exactly
    double worst = 0;
    for (int k = 1; k < samples; ++k) {
      const double r = K::support * h * k / samples;
      // Skip the cubic spline's knot (W''' jumps there, W' is continuous) and the support edge.
      if (std::abs(r - h) < 2 * delta || r + delta >= K::support * h) continue;
      const double fd =
          (K::template W<d>(r + delta, h) - K::template W<d>(r - delta, h)) / (2 * delta);
      worst = std::max(worst, std::abs(fd - K::template dW<d>(r, h)) / scale);
    }
    CAPTURE(K::name, d, h, worst);
    CHECK(worst < 1e-8);
  }
}

TEMPLATE_TEST_CASE("kernel dW_r is dW / r, finite at r = 0, zero outside the support", "[kernel]",
                   SHATTER_ALL_KERNEL_CASES) {
  // The pair passes take grad_i W_ij = dW_r(r, h) x_ij (sph/pair_rates.hpp); dW_r is written
  // with the factor q of dW cancelled, so it must equal dW / r to round-off where both exist.
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  for (const double h : {1.0, 0.37, 2.5e-4}) {
    const double scale = std::abs(K::template dW<d>(0.5 * h, h)) / (0.5 * h);  // a typical value
    double worst = 0;
    for (int k = 1; k < 1000; ++k) {
      const double r = K::support * h * k / 1000;
      worst = std::max(worst,
                       std::abs(K::template dW_r<d>(r, h) - K::template dW<d>(r, h) / r) / scale);
    }
    CAPTURE(K::name, d, h, worst);
    CHECK(worst < 1e-13);
    // r -> 0: the limit W''(0), the value of dW / r at a small r (W' is odd, W'' smooth at 0).
    const double r0 = 1e-7 * h;
    CHECK(std::isfinite(K::template dW_r<d>(0.0, h)));
    CHECK(K::template dW_r<d>(0.0, h) == Approx(K::template dW<d>(r0, h) / r0).epsilon(1e-5));
    CHECK(K::template dW_r<d>(K::support * h, h) == 0.0);
    CHECK(K::template dW_r<d>(1.5 * K::support * h, h) == 0.0);
  }
}

TEMPLATE_TEST_CASE("kernel has compact support, is positive inside and decreasing", "[kernel]",
                   SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  for (const double h : smoothing_lengths) {
    CAPTURE(K::name, d, h);
    const double rs = K::support * h;
    // Outside and on the support radius: exactly zero.
    for (const double r : {rs, rs * (1 + 1e-12), 1.5 * rs, 1e3 * rs}) {
      CHECK(K::template W<d>(r, h) == 0.0);
      CHECK(K::template dW<d>(r, h) == 0.0);
    }
    // The profile tends to zero at the edge (continuity, not only a cut-off).
    CHECK(K::template W<d>(rs * (1 - 1e-4), h) < 1e-6 * K::template W<d>(0.0, h));
    // Flat at the centre: W'(0) = 0, as a C1 radial function must be.
    CHECK(K::template dW<d>(0.0, h) == 0.0);
    // Positive inside, strictly decreasing: W > 0 and dW < 0 for 0 < r < support h, and W on
    // a fine grid is monotone.
    double prev = K::template W<d>(0.0, h);
    CHECK(prev > 0.0);
    const int samples = 4001;
    int not_positive = 0, not_decreasing = 0, slope_not_negative = 0;
    for (int k = 1; k < samples; ++k) {
      const double r = rs * k / samples;
      const double w = K::template W<d>(r, h);
      not_positive += !(w > 0.0);
      not_decreasing += !(w < prev);
      slope_not_negative += !(K::template dW<d>(r, h) < 0.0);
      prev = w;
    }
    CHECK(not_positive == 0);
    CHECK(not_decreasing == 0);
    CHECK(slope_not_negative == 0);
    // The cubic spline's pieces meet at q = 1 with continuous W and dW.
    if constexpr (std::is_same_v<K, CubicSpline>) {
      const double e = 1e-9 * h;
      CHECK(std::abs(K::template W<d>(h - e, h) - K::template W<d>(h + e, h)) <
            1e-7 * K::template W<d>(0.0, h));
      CHECK(std::abs(K::template dW<d>(h - e, h) - K::template dW<d>(h + e, h)) <
            1e-7 * K::template W<d>(0.0, h) / h);
    }
  }
}

TEMPLATE_TEST_CASE("kernel scales with h as h^-d W(r/h, 1)", "[kernel]", SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  for (const double h : smoothing_lengths) {
    for (const double q : {0.0, 0.3, 0.99, 1.0, 1.5, 1.9}) {
      CAPTURE(K::name, d, h, q);
      // q h / h differs from q by an ulp; near the edge the profile ~ (1 - s)^6 amplifies that
      // by 6/(1 - s) <= 120 at q = 1.9: relative 1e-13 leaves a margin of ~4.
      const double w1 = K::template W<d>(q, 1.0), dw1 = K::template dW<d>(q, 1.0);
      CHECK(K::template W<d>(q * h, h) == Approx(w1 / std::pow(h, d)).epsilon(1e-13));
      CHECK(K::template dW<d>(q * h, h) ==
            Approx(dw1 / std::pow(h, d + 1)).epsilon(1e-13).margin(1e-300));
    }
  }
}

TEMPLATE_TEST_CASE("kernel works in single precision", "[kernel]", SHATTER_ALL_KERNEL_CASES) {
  using K = typename TestType::Kernel;
  constexpr int d = TestType::dim;
  static_assert(shatter::kernel::Kernel<K, d, float>);
  // Midpoint sum in float over 20000 shells: error ~ 1e-6 from float round-off of W.
  const int n = 20000;
  const float h = 0.5f;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const float r = static_cast<float>(K::support * h * (k + 0.5) / n);
    sum += static_cast<double>(K::template W<d>(r, h)) * std::pow(double(r), d - 1);
  }
  sum *= sphere_area<d>() * K::support * h / n;
  CAPTURE(K::name, d, sum);
  CHECK(std::abs(sum - 1.0) < 1e-5);
}
