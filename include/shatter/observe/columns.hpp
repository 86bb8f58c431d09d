// SPDX-License-Identifier: MIT
#pragma once
// Recorded columns of an observer, named with their units for CSV output
// (io::write_csv(path, c.header, c.data)), and the history of one point's state that the
// tracer and the gauge share. No file I/O here.
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "shatter/core/types.hpp"

namespace shatter::observe {

/// \brief Header names (with units, e.g. "velocity_x_m_per_s") and one data column per name,
/// all of one length: what `shatter::io::write_csv(path, header, data)` takes.
struct Columns {
  std::vector<std::string> header;
  std::vector<std::vector<double>> data;

  void add(std::string name, std::vector<double> column) {
    header.push_back(std::move(name));
    data.push_back(std::move(column));
  }
};

/// \brief Axis letter of component d (x, y, z), for column names.
inline const char* axis_name(int d) {
  return d == 0 ? "x" : d == 1 ? "y" : "z";
}

/// \brief The state history of one point over time, SI units: time [s], velocity [m/s], total
/// stress sigma = S - p I [Pa] (tension positive, all six components, also in 1D and 2D where
/// xz = yz = 0), pressure p [Pa] (compression positive) and damage [-]. Tracer and Gauge add
/// to it; its accessors are theirs.
template <int Dim>
class PointHistory {
 public:
  static constexpr int dim = Dim;

  const std::vector<double>& time() const { return t_; }
  /// Velocity component d [m/s].
  const std::vector<double>& velocity(int d) const { return v_.at(std::size_t(d)); }
  /// Total stress component sigma_ij [Pa], tension positive (sigma_ij = sigma_ji).
  const std::vector<double>& stress(int i, int j) const { return sigma_.at(voigt(i, j)); }
  /// Pressure [Pa], compression positive.
  const std::vector<double>& pressure() const { return p_; }
  /// Damage in [0, 1] (0 for models without damage).
  const std::vector<double>& damage() const { return damage_; }
  std::size_t samples() const { return t_.size(); }

 protected:
  /// Components in the order xx, yy, zz, xy, xz, yz (as SymTensor3).
  static std::size_t voigt(int i, int j) {
    if (i == j) return std::size_t(i);
    const int lo = i < j ? i : j, hi = i < j ? j : i;
    return lo == 0 ? (hi == 1 ? 3 : 4) : 5;
  }

  /// Appends one sample; `sigma` is the 3x3 total stress [Pa].
  void push(double t, const Vec<Dim, double>& v, const Mat3<double>& sigma, double p,
            double damage) {
    t_.push_back(t);
    for (int d = 0; d < Dim; ++d) v_[std::size_t(d)].push_back(v[d]);
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) sigma_[voigt(i, j)].push_back(0.5 * (sigma(i, j) + sigma(j, i)));
    p_.push_back(p);
    damage_.push_back(damage);
  }

  /// Adds the columns after time (which the caller adds first): velocity, the stress
  /// components that can be non-zero in Dim dimensions (xz, yz only in 3D), pressure, damage.
  void add_state_columns(Columns& c) const {
    for (int d = 0; d < Dim; ++d)
      c.add(std::string("velocity_") + axis_name(d) + "_m_per_s", v_[std::size_t(d)]);
    static constexpr const char* names[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
    const int n = Dim == 3 ? 6 : 4;
    for (int k = 0; k < n; ++k) c.add(std::string("stress_") + names[k] + "_pa", sigma_[k]);
    c.add("pressure_pa", p_);
    c.add("damage", damage_);
  }

 public:
  template <class Ar>
  void serialize(Ar& ar) {
    ar(t_, v_, sigma_, p_, damage_);
  }

 private:
  std::vector<double> t_;
  std::array<std::vector<double>, Dim> v_;
  std::array<std::vector<double>, 6> sigma_;
  std::vector<double> p_, damage_;
};

}  // namespace shatter::observe
