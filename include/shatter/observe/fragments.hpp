// SPDX-License-Identifier: MIT
#pragma once
// Fragments of a broken body (connected components of the pairs that still join), their size
// distribution, and the conoid of a struck ceramic tile with the half-angle of its cone crack.
#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <numeric>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/core/error.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/core/types.hpp"
#include "shatter/neighbour/pair_list.hpp"

namespace shatter::observe {

/// \brief One fragment: a connected set of particles of one body. Mass is per metre of depth in
/// 2D (per unit area in 1D), as the particles' masses are.
template <int Dim>
struct Fragment {
  std::uint16_t body = 0;
  std::size_t particles = 0;
  double mass = 0;                                       ///< [kg] (2D: kg/m)
  Vec<Dim, double> centroid = Vec<Dim, double>::Zero();  ///< centre of mass [m]
  Vec<Dim, double> velocity = Vec<Dim, double>::Zero();  ///< mass-weighted mean [m/s]
  template <class Ar>
  void serialize(Ar& ar) {
    ar(body, particles, mass, centroid, velocity);
  }
};

/// \brief Every fragment of a particle set: `label[i]` is the fragment of owned particle i, an
/// index into `fragments`, which are sorted by mass, heaviest first.
template <int Dim>
struct FragmentSet {
  std::vector<std::uint32_t> label;
  std::vector<Fragment<Dim>> fragments;
};

namespace detail {

/// Union-find with path compression and union by size: near-linear in the number of pairs, so
/// labelling a million-particle scene costs about one pass over its pair list.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t(0));
  }
  std::uint32_t find(std::uint32_t i) {
    std::uint32_t root = i;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[i] != root) {
      const std::uint32_t next = parent_[i];
      parent_[i] = root;
      i = next;
    }
    return root;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

template <class Joined>
concept JoinPredicate = std::predicate<Joined&, std::size_t, std::uint32_t, std::uint32_t>;

/// Joins i and j for every entry k of row i with joined(i, j, k), both owned and of one body.
/// Rows past the list's end have no entries (a list that holds only some bodies' rows).
template <int Dim, class Real, JoinPredicate Joined>
void join_rows(DisjointSets& sets, const Particles<Dim, Real>& ps, std::size_t owned,
               const neighbour::PairList& pairs, Joined& joined) {
  const std::size_t rows = std::min(owned, pairs.particles());
  for (std::size_t i = 0; i < rows; ++i)
    for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
      const std::uint32_t j = pairs.index[k];
      // Ghosts are images of owned particles, and fragments are per body.
      if (j >= owned || ps.body[i] != ps.body[j]) continue;
      if (joined(i, j, k)) sets.unite(std::uint32_t(i), j);
    }
}

/// The fragments of the sets, heaviest first; equal masses keep the order of their first
/// particle, so the labels do not depend on the sort's implementation.
template <int Dim, class Real>
FragmentSet<Dim> collect(DisjointSets& sets, const Particles<Dim, Real>& ps, std::size_t owned) {
  using V = Vec<Dim, double>;
  constexpr std::uint32_t none = ~std::uint32_t(0);
  std::vector<std::uint32_t> of_root(owned, none), first(owned);
  std::vector<Fragment<Dim>> found;
  std::vector<V> sum_x;
  for (std::size_t i = 0; i < owned; ++i) {
    const std::uint32_t r = sets.find(std::uint32_t(i));
    if (of_root[r] == none) {
      of_root[r] = std::uint32_t(found.size());
      found.push_back({ps.body[i], 0, 0.0, V::Zero(), V::Zero()});
      sum_x.push_back(V::Zero());
    }
    first[i] = of_root[r];
    Fragment<Dim>& f = found[first[i]];
    const double m = double(ps.m[i]);
    ++f.particles;
    f.mass += m;
    sum_x[first[i]] += m * ps.x[i].template cast<double>();
    f.velocity += m * ps.v[i].template cast<double>();  // momentum until divided below
  }
  for (std::size_t q = 0; q < found.size(); ++q) {
    // Massless particles (none in a scene) would leave 0/0: their fragment is put at the origin.
    if (found[q].mass > 0) {
      found[q].centroid = sum_x[q] / found[q].mass;
      found[q].velocity /= found[q].mass;
    }
  }
  std::vector<std::uint32_t> order(found.size());
  std::iota(order.begin(), order.end(), std::uint32_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return found[a].mass > found[b].mass; });
  std::vector<std::uint32_t> rank(found.size());
  FragmentSet<Dim> out;
  out.fragments.reserve(found.size());
  for (std::size_t q = 0; q < order.size(); ++q) {
    rank[order[q]] = std::uint32_t(q);
    out.fragments.push_back(found[order[q]]);
  }
  out.label.resize(owned);
  for (std::size_t i = 0; i < owned; ++i) out.label[i] = rank[first[i]];
  return out;
}

}  // namespace detail

/// \brief Fragments of the owned particles [0, owned): particles i and j are in one fragment
/// when a chain of pair-list entries k (row i, neighbour j) with joined(i, j, k) true links them.
/// Ghosts (index >= owned) are ignored, and entries between different bodies never join, so
/// every fragment belongs to one body. A particle joined to none is a fragment of its own.
template <int Dim, class Real, class Joined>
requires detail::JoinPredicate<Joined> FragmentSet<Dim> label_fragments(
    const Particles<Dim, Real>& ps, std::size_t owned, const neighbour::PairList& pairs,
    Joined&& joined) {
  require(owned <= ps.size(), "label_fragments", "owned particles", double(owned),
          "[0, particle count]");
  detail::DisjointSets sets(owned);
  detail::join_rows(sets, ps, owned, pairs, joined);
  return detail::collect(sets, ps, owned);
}

/// \brief Fragments of a simulation's owned particles (label_fragments with the scheme's notion
/// of "still joined"):
/// - bodies with fixed connectivity and pseudo-springs: an intact spring with f > 0 joins. A
///   failed spring does not, closed or open: both its particles have failed (D = 1), and
///   comminuted material is counted as powder, one fragment per particle, even while the failed
///   springs still carry its compression;
/// - bodies that rebuild their list every step (bodies()[b].rebuilt, e.g. a metal projectile
///   with sph::PerBody): every neighbour within the kernel support joins (state().rebuilt_pairs;
///   with ordinary SPH the interaction list itself);
/// - schemes without bonds: every entry of the interaction list joins.
template <class Sim>
FragmentSet<Sim::dim> fragments_of(const Sim& sim) {
  using S = typename Sim::StateT::SchemeT;
  const auto& st = sim.state();
  const auto& ps = sim.particles();
  const std::size_t owned = sim.owned();
  detail::DisjointSets sets(owned);
  if constexpr (S::Bonds::enabled) {
    const auto& sp = sim.springs();
    auto intact = [&](std::size_t, std::uint32_t, std::uint32_t k) {
      return sp.status[k] == bond::SpringStatus::intact && sp.f[k] > 0;
    };
    detail::join_rows(sets, ps, owned, sim.pairs(), intact);
  } else {
    auto every = [](std::size_t, std::uint32_t, std::uint32_t) { return true; };
    detail::join_rows(sets, ps, owned, sim.pairs(), every);
  }
  if constexpr (S::Interaction::per_body) {
    // Only the rebuilt bodies have rows here (the fixed bodies' rows are empty).
    const auto& bodies = sim.bodies();
    auto rebuilt = [&](std::size_t i, std::uint32_t, std::uint32_t) {
      return bodies[ps.body[i]].rebuilt;
    };
    detail::join_rows(sets, ps, owned, st.rebuilt_pairs, rebuilt);
  }
  return detail::collect(sets, ps, owned);
}

/// \brief Fragment size distribution of one body: out[b] counts its fragments of n particles
/// with 2^b <= n < 2^(b+1) (bins 1, 2-3, 4-7, ...), for a log-log size plot. Empty when the
/// body has no fragment; otherwise the last bin holds the largest fragment.
template <int Dim>
std::vector<std::size_t> size_histogram(const FragmentSet<Dim>& set, std::uint16_t body) {
  std::vector<std::size_t> out;
  for (const auto& f : set.fragments) {
    if (f.body != body || f.particles == 0) continue;
    const std::size_t bin = std::size_t(std::bit_width(f.particles)) - 1;  // floor(log2 n)
    if (out.size() <= bin) out.resize(bin + 1, 0);
    ++out[bin];
  }
  return out;
}

/// \brief The cone crack of a struck tile and the conoid inside it (conoid_fit).
struct ConoidFit {
  std::optional<double> half_angle_deg;  ///< from the shot axis [deg]; none: too few rows
  std::size_t rows_used = 0;  ///< rows in the final fit (without a fit: rows with a point)
  std::vector<double> depth_m, edge_m;  ///< those rows' boundary points d, e [m]
  std::size_t particles = 0;            ///< undamaged tile particles inside the fitted cone
  double mass = 0;                      ///< their mass [kg/m of depth, plane strain]
  template <class Ar>
  void serialize(Ar& ar) {
    ar(half_angle_deg, rows_used, depth_m, edge_m, particles, mass);
  }
};

/// \brief Finds the cone crack in a tile's damage map and fits its half-angle (2D plane strain).
///
/// Coordinates: x across, the shot axis at x = 0; y along the shot, the struck face at y = 0,
/// the tile in -h_c <= y <= 0; the projectile's half width a_p [m]. Arrays are per particle
/// (every body; `body` picks the tile's, `tile_body`).
///
/// In each lattice row (rows of one `spacing` [m] in depth d = -y) from 2 spacings below the
/// face to 1 spacing above the rear face, the crack is the innermost tile particle with
/// damage >= D_crack and |x| >= a_p: the crack that runs from the contact edge outward and down.
/// Only particles beyond the footprint count, so the crushed zone under the nose is ignored, and
/// failed particles farther out (radial or spall cracks) are hidden behind the cone's own. Its
/// point is (d, e = |x| - a_p). The half-angle phi from the axis is atan of the least-squares
/// slope of e against d through the origin, tan(phi) = sum(e d) / sum(d^2). Rows whose e lies
/// more than 3 spacings (along the row, where the point was searched) from that first fit are
/// dropped and the fit is made once more; fewer than 4 rows left give no angle.
///
/// Florence's model of a ceramic-faced armour (Florence 1969, AMMRC CR 69-15) spreads the load
/// over a conoid whose base radius is a = a_p + 2 h_c: tan(phi) = 2, a half-angle of about
/// 63 deg (63.4), the figure a fitted cone is compared with. The fit goes through the contact edge
/// (e = 0 at d = 0) because that is where the cone crack starts (the Hertzian ring crack at the
/// edge of the contact), and because the rows nearest the face, where the crushed zone spreads past
/// the footprint, are left out: a free intercept would move the apex with them and trade it against
/// the angle.
///
/// The conoid is every tile particle with damage < D_crack and |x| <= a_p + d tan(phi): the
/// intact material the fitted cone encloses. Its count and mass (`mass` [kg/m]) are reported.
inline ConoidFit conoid_fit(std::span<const double> x, std::span<const double> y,
                            std::span<const double> damage, std::span<const double> mass,
                            std::span<const std::uint16_t> body, std::uint16_t tile_body,
                            double a_p, double h_c, double spacing, double D_crack = 1.0) {
  const std::size_t n = x.size();
  require(y.size() == n && damage.size() == n && mass.size() == n && body.size() == n, "conoid_fit",
          "array sizes (y, damage, mass, body against x)", double(n), "all equal to the size of x");
  require(a_p >= 0, "conoid_fit", "projectile half width a_p", a_p, "[0, inf)", "m");
  require_positive("conoid_fit", "tile thickness h_c", h_c, "m");
  require_positive("conoid_fit", "spacing", spacing, "m");
  const long rows = std::lround(h_c / spacing);
  const long first = 2, last = rows - 2;  // row r holds depths [r s, (r + 1) s)
  ConoidFit out;
  std::vector<double> d_row, e_row;
  if (last >= first) {
    const std::size_t nr = std::size_t(last - first + 1);
    std::vector<double> best(nr, -1.0), depth(nr, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (body[i] != tile_body || damage[i] < D_crack || std::abs(x[i]) < a_p) continue;
      const double d = -y[i];
      const long r = long(std::floor(d / spacing));
      if (r < first || r > last) continue;
      const double e = std::abs(x[i]) - a_p;
      double& b = best[std::size_t(r - first)];
      if (b < 0 || e < b) {
        b = e;
        depth[std::size_t(r - first)] = d;
      }
    }
    for (std::size_t q = 0; q < nr; ++q)
      if (best[q] >= 0) {
        d_row.push_back(depth[q]);
        e_row.push_back(best[q]);
      }
  }
  auto slope = [](const std::vector<double>& d, const std::vector<double>& e) {
    double ed = 0, dd = 0;
    for (std::size_t q = 0; q < d.size(); ++q) {
      ed += e[q] * d[q];
      dd += d[q] * d[q];
    }
    return ed / dd;
  };
  constexpr std::size_t min_rows = 4;
  if (d_row.size() < min_rows) {  // no fit: report the points that were found
    out.rows_used = d_row.size();
    out.depth_m = std::move(d_row);
    out.edge_m = std::move(e_row);
    return out;
  }
  const double k0 = slope(d_row, e_row);
  for (std::size_t q = 0; q < d_row.size(); ++q)
    if (std::abs(e_row[q] - k0 * d_row[q]) <= 3.0 * spacing) {
      out.depth_m.push_back(d_row[q]);
      out.edge_m.push_back(e_row[q]);
    }
  out.rows_used = out.depth_m.size();
  if (out.rows_used < min_rows) return out;
  const double k = slope(out.depth_m, out.edge_m);
  constexpr double deg = 180.0 / 3.14159265358979323846;
  out.half_angle_deg = std::atan(k) * deg;
  for (std::size_t i = 0; i < n; ++i) {
    if (body[i] != tile_body || damage[i] >= D_crack) continue;
    if (std::abs(x[i]) <= a_p + (-y[i]) * k) {
      ++out.particles;
      out.mass += mass[i];
    }
  }
  return out;
}

}  // namespace shatter::observe
