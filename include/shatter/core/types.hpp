// SPDX-License-Identifier: MIT
#pragma once
// Fixed-size vector and tensor types. Dimension and precision are template parameters so that
// 1D, 2D and 3D schemes live in one program; fixed-size Eigen types unroll to straight-line code.
#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <type_traits>

/// Inlines every call inside a function (or lambda: after its parameter list), recursively,
/// where a profile shows that the compiler's heuristics outline a hot callee: pass 2's pair
/// visitor (sph/pair_rates.hpp, bench/README.md). Not under AddressSanitizer: there each
/// flattened row is one function holding every inlined call's instrumented locals, and the
/// compiler's expansion of them dominates the build (tests/sph at -Og with ASan and UBSan,
/// scripts/sanitize.sh: 399 s of CPU with flattening, 130 s without, 2026-12-25), while a
/// sanitizer build measures no speed. What is computed does not depend on it (the lane passes'
/// bit-for-bit tests against the scalar pass run, and pass, in both builds).
#if defined(__SANITIZE_ADDRESS__)
#define SHATTER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHATTER_ASAN 1
#endif
#endif
#if (defined(__GNUC__) || defined(__clang__)) && !defined(SHATTER_ASAN)
#define SHATTER_FLATTEN __attribute__((flatten))
#else
#define SHATTER_FLATTEN
#endif

namespace shatter {

/// \brief Position, velocity or force in Dim dimensions [SI units of the quantity].
template <int Dim, class Real = double>
using Vec = Eigen::Matrix<Real, Dim, 1>;

/// \brief Dim x Dim matrix (velocity gradient, gradient-correction matrix).
template <int Dim, class Real = double>
using Mat = Eigen::Matrix<Real, Dim, Dim>;

/// \brief Full 3x3 tensor. Stress is always 3x3, also in 1D (uniaxial strain) and 2D (plane
/// strain), because plasticity and the Johnson-Holmquist envelopes need the out-of-plane parts.
template <class Real = double>
using Mat3 = Eigen::Matrix<Real, 3, 3>;

/// \brief Symmetric 3x3 tensor stored as 6 components (xx, yy, zz, xy, xz, yz).
///
/// Storage type for per-particle stress: 48 bytes instead of 72 for a full matrix. Arithmetic
/// is done on Mat3 inside point functions; conversion is inlined.
template <class Real = double>
struct SymTensor3 {
  std::array<Real, 6> c{};  // xx, yy, zz, xy, xz, yz

  static SymTensor3 from(const Mat3<Real>& m) {
    return {{m(0, 0), m(1, 1), m(2, 2), Real(0.5) * (m(0, 1) + m(1, 0)),
             Real(0.5) * (m(0, 2) + m(2, 0)), Real(0.5) * (m(1, 2) + m(2, 1))}};
  }
  Mat3<Real> matrix() const {
    Mat3<Real> m;
    m << c[0], c[3], c[4], c[3], c[1], c[5], c[4], c[5], c[2];
    return m;
  }
  /// Upper-left Dim x Dim block: the part that enters the momentum equation in Dim dimensions.
  template <int Dim>
  Mat<Dim, Real> block() const {
    if constexpr (Dim == 1) {
      return Mat<1, Real>::Constant(c[0]);
    } else if constexpr (Dim == 2) {
      Mat<2, Real> m;
      m << c[0], c[3], c[3], c[1];
      return m;
    } else {
      return matrix();
    }
  }
  Real trace() const { return c[0] + c[1] + c[2]; }
};

/// \brief Symmetric 3x3 tensor with zero out-of-plane shear (xz = yz = 0), stored as 4
/// components (xx, yy, zz, xy): the stress of plane strain (2D) and uniaxial strain (1D).
///
/// In those states the velocity gradient has no xz, yz parts and the spin is a rotation about
/// z, so every constitutive update keeps xz = yz = 0 if they start at zero: 32 bytes instead
/// of 48 lose nothing. `from` drops the xz, yz components of its argument.
template <class Real = double>
struct PlaneSymTensor {
  std::array<Real, 4> c{};  // xx, yy, zz, xy

  static PlaneSymTensor from(const Mat3<Real>& m) {
    return {{m(0, 0), m(1, 1), m(2, 2), Real(0.5) * (m(0, 1) + m(1, 0))}};
  }
  Mat3<Real> matrix() const {
    Mat3<Real> m;
    m << c[0], c[3], Real(0), c[3], c[1], Real(0), Real(0), Real(0), c[2];
    return m;
  }
  /// Upper-left Dim x Dim block (Dim = 1 or 2).
  template <int Dim>
  Mat<Dim, Real> block() const {
    static_assert(Dim == 1 || Dim == 2, "PlaneSymTensor: 1D and 2D only");
    if constexpr (Dim == 1) {
      return Mat<1, Real>::Constant(c[0]);
    } else {
      Mat<2, Real> m;
      m << c[0], c[3], c[3], c[1];
      return m;
    }
  }
  Real trace() const { return c[0] + c[1] + c[2]; }
};

/// \brief Per-particle stress storage in Dim dimensions: PlaneSymTensor in 1D and 2D,
/// SymTensor3 in 3D.
template <int Dim, class Real = double>
using StressTensor = std::conditional_t<Dim == 3, SymTensor3<Real>, PlaneSymTensor<Real>>;

/// \brief Symmetric Dim x Dim matrix stored as its upper triangle, Dim (Dim + 1) / 2 components
/// (row by row: xx[, xy, yy][, xz, yz, zz] in the order (0,0), (0,1), (1,1), (0,2), (1,2), (2,2)).
///
/// Storage type for the per-particle gradient-correction matrix, which is symmetric because
/// grad W_ij is parallel to x_ij (see sph/correction.hpp): 24 bytes instead of 32 in 2D, 48
/// instead of 72 in 3D.
template <int Dim, class Real = double>
struct SymMat {
  static constexpr int size = Dim * (Dim + 1) / 2;
  std::array<Real, size> c{};

  /// Index of component (a, b), a <= b.
  static constexpr int index(int a, int b) { return b * (b + 1) / 2 + a; }

  static SymMat identity() {
    if constexpr (Dim == 1)
      return {{Real(1)}};
    else if constexpr (Dim == 2)
      return {{Real(1), Real(0), Real(1)}};
    else
      return {{Real(1), Real(0), Real(1), Real(0), Real(0), Real(1)}};
  }
  /// The upper triangle of m (m is taken to be symmetric; its lower triangle is not read).
  static SymMat from(const Mat<Dim, Real>& m) {
    if constexpr (Dim == 1)
      return {{m(0, 0)}};
    else if constexpr (Dim == 2)
      return {{m(0, 0), m(0, 1), m(1, 1)}};
    else
      return {{m(0, 0), m(0, 1), m(1, 1), m(0, 2), m(1, 2), m(2, 2)}};
  }
  Mat<Dim, Real> matrix() const {
    Mat<Dim, Real> m;
    if constexpr (Dim == 1)
      m << c[0];
    else if constexpr (Dim == 2)
      m << c[0], c[1], c[1], c[2];
    else
      m << c[0], c[1], c[3], c[1], c[2], c[4], c[3], c[4], c[5];
    return m;
  }
  Real operator()(int a, int b) const { return a <= b ? c[index(a, b)] : c[index(b, a)]; }
};

/// \brief Embed a Dim x Dim matrix into 3x3 with zero out-of-plane rows and columns
/// (uniaxial strain in 1D, plane strain in 2D).
template <int Dim, class Real>
Mat3<Real> embed3(const Mat<Dim, Real>& a) {
  Mat3<Real> m = Mat3<Real>::Zero();
  m.template topLeftCorner<Dim, Dim>() = a;
  return m;
}

/// \brief Deviatoric part of a 3x3 tensor.
template <class Real>
Mat3<Real> deviator(const Mat3<Real>& a) {
  return a - (a.trace() / Real(3)) * Mat3<Real>::Identity();
}

/// \brief Von Mises equivalent of a deviatoric tensor S: sqrt(3/2 S:S) [unit of S].
template <class Real>
Real von_mises(const Mat3<Real>& s) {
  return std::sqrt(Real(1.5) * s.squaredNorm());
}

}  // namespace shatter
