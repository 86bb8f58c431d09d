// SPDX-License-Identifier: MIT
#pragma once
// Domain decomposition without a transport: recursive coordinate bisection by particle count,
// the halo of a rank (the other ranks' particles within a reach of its own), and the cut of a
// whole state down to one rank's particles and halo. The MPI policy (solver/mpi.hpp) builds on
// these; they need no MPI, so the serial tests check them.
//
// Recursive coordinate bisection: Berger & Bokhari 1987, "A partitioning strategy for
// nonuniform problems on multiprocessors", IEEE Trans. Comput. C-36:570, as Zoltan's RCB and
// LAMMPS' `balance rcb` use it: split the longest extent of the box at the particle count that
// gives each half its share of the ranks, and recurse.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include <fmt/format.h>

#include "shatter/core/error.hpp"
#include "shatter/core/types.hpp"
#include "shatter/solver/state.hpp"

namespace shatter::solver {

namespace detail {
/// Recursive coordinate bisection of x into `parts`: each box is cut across its longest extent
/// where `split(points, n, axis, left, ranks)` says (it may reorder the n point indices and
/// returns how many go to the first `left` of the box's `ranks`, those first in its order).
/// Ties along the axis are broken by index, so every rank and run gets the same result.
template <int Dim, class Real, class Split>
std::vector<int> bisect(std::span<const Vec<Dim, Real>> x, int parts, Split&& split) {
  std::vector<int> owner(x.size(), 0);
  std::vector<std::uint32_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0u);
  // Explicit stack of (first, last, first rank, ranks): no recursion depth to worry about.
  struct Part {
    std::size_t first, last;
    int rank, ranks;
  };
  std::vector<Part> todo{{0, idx.size(), 0, parts}};
  while (!todo.empty()) {
    const Part p = todo.back();
    todo.pop_back();
    if (p.ranks == 1 || p.last == p.first) {
      for (std::size_t k = p.first; k < p.last; ++k) owner[idx[k]] = p.rank;
      continue;
    }
    Vec<Dim, Real> lo = x[idx[p.first]], hi = lo;
    for (std::size_t k = p.first; k < p.last; ++k) {
      lo = lo.cwiseMin(x[idx[k]]);
      hi = hi.cwiseMax(x[idx[k]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int left = p.ranks / 2;
    const std::size_t k = split(idx.data() + p.first, p.last - p.first, axis, left, p.ranks);
    todo.push_back({p.first, p.first + k, p.rank, left});
    todo.push_back({p.first + k, p.last, p.rank + left, p.ranks - left});
  }
  return owner;
}
}  // namespace detail

/// \brief The rank of every point: recursive coordinate bisection of `x` into `parts` sets
/// whose sizes differ by at most one point per level of the recursion (a part of p ranks gets
/// round(n q / p) points for its first q = p / 2 ranks). Ties along the cut axis are broken by
/// the point's index, so the result is the same on every rank and every run.
template <int Dim, class Real>
std::vector<int> bisect_by_count(std::span<const Vec<Dim, Real>> x, int parts) {
  require(parts >= 1, "bisect_by_count", "parts", double(parts), "[1, inf)");
  return detail::bisect(
      x, parts, [&](std::uint32_t* b, std::size_t n, int axis, int left, int ranks) {
        const std::size_t k = (n * std::size_t(left) + std::size_t(ranks) / 2) / std::size_t(ranks);
        std::nth_element(b, b + k, b + n, [&](std::uint32_t i, std::uint32_t j) {
          return x[i][axis] < x[j][axis] || (x[i][axis] == x[j][axis] && i < j);
        });
        return k;
      });
}

/// \brief Recursive coordinate bisection of `x` into `parts` sets of nearly equal total weight
/// (`w`, one positive weight a point: the work it costs a step). Each cut lies along the longest
/// extent of its box, at the first point where the running weight (points in the order of that
/// coordinate, ties by index) reaches the share of the first half of the ranks. Every part gets
/// at least one point while there are as many points as parts. With equal weights it cuts where
/// bisect_by_count does, to a point.
template <int Dim, class Real>
std::vector<int> bisect_by_weight(std::span<const Vec<Dim, Real>> x, std::span<const double> w,
                                  int parts) {
  require(parts >= 1, "bisect_by_weight", "parts", double(parts), "[1, inf)");
  require(w.size() == x.size(), "bisect_by_weight", "weights", double(w.size()),
          fmt::format("one a point ({})", x.size()));
  for (double v : w)
    require(v > 0 && std::isfinite(v), "bisect_by_weight", "weight", v, "(0, inf)");
  return detail::bisect(
      x, parts, [&](std::uint32_t* b, std::size_t n, int axis, int left, int ranks) {
        std::sort(b, b + n, [&](std::uint32_t i, std::uint32_t j) {
          return x[i][axis] < x[j][axis] || (x[i][axis] == x[j][axis] && i < j);
        });
        double total = 0;
        for (std::size_t k = 0; k < n; ++k) total += w[b[k]];
        const double share = total * double(left) / double(ranks);
        std::size_t k = 0;
        for (double run = 0; k < n && run + 0.5 * w[b[k]] < share; ++k) run += w[b[k]];
        // Enough points on each side for its ranks, while there are enough at all.
        const std::size_t at_least = std::min<std::size_t>(std::size_t(left), n),
                          at_most = n - std::min<std::size_t>(std::size_t(ranks - left), n);
        return at_least <= at_most ? std::clamp(k, at_least, at_most) : at_least;
      });
}

/// \brief The halo of `rank`: every point owned by another rank within distance `reach` (< reach)
/// of a point `rank` owns, sorted by owner and then by index (so each owner's points are one
/// contiguous range, in the order that owner sends them). A grid of cells of side `reach` over
/// the owned points; each other point looks into its own and the adjacent cells.
template <int Dim, class Real>
std::vector<std::uint32_t> halo_of(std::span<const Vec<Dim, Real>> x, std::span<const int> owner,
                                   int rank, Real reach) {
  require(reach > Real(0) && std::isfinite(double(reach)), "halo_of", "reach", double(reach),
          "(0, inf)", "m");
  std::vector<std::uint32_t> halo;
  if (x.empty()) return halo;
  Vec<Dim, Real> lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::array<std::int64_t, Dim> cells{};
  for (int d = 0; d < Dim; ++d)
    cells[d] = std::int64_t(std::floor(double((hi[d] - lo[d]) / reach))) + 1;
  const auto cell_of = [&](const Vec<Dim, Real>& p) {
    std::array<std::int64_t, Dim> c{};
    for (int d = 0; d < Dim; ++d)
      c[d] = std::clamp<std::int64_t>(std::int64_t(std::floor(double((p[d] - lo[d]) / reach))), 0,
                                      cells[d] - 1);
    return c;
  };
  const auto key_of = [&](const std::array<std::int64_t, Dim>& c) {
    std::int64_t k = 0;
    for (int d = Dim - 1; d >= 0; --d) k = k * cells[d] + c[d];
    return k;
  };
  // The owned points by cell.
  std::vector<std::pair<std::int64_t, std::uint32_t>> mine;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    if (owner[i] == rank) mine.push_back({key_of(cell_of(x[i])), i});
  std::sort(mine.begin(), mine.end());
  const Real r2 = reach * reach;
  int offsets = 1;
  for (int d = 0; d < Dim; ++d) offsets *= 3;
  for (std::uint32_t j = 0; j < x.size(); ++j) {
    if (owner[j] == rank) continue;
    const auto c = cell_of(x[j]);
    bool near = false;
    for (int o = 0; o < offsets && !near; ++o) {
      std::array<std::int64_t, Dim> n = c;
      bool inside = true;
      for (int d = 0, q = o; d < Dim; ++d, q /= 3) {
        n[d] += q % 3 - 1;
        inside = inside && n[d] >= 0 && n[d] < cells[d];
      }
      if (!inside) continue;
      const std::int64_t key = key_of(n);
      auto it = std::lower_bound(mine.begin(), mine.end(), std::pair{key, std::uint32_t(0)});
      for (; it != mine.end() && it->first == key && !near; ++it)
        near = (x[it->second] - x[j]).squaredNorm() < r2;
    }
    if (near) halo.push_back(j);
  }
  std::stable_sort(halo.begin(), halo.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return owner[a] < owner[b]; });
  return halo;
}

/// \brief Cuts a whole state, before its pair lists are built, down to the particles `keep`:
/// the first `owned` of them (ascending indices) become the owned particles, the rest the
/// ghosts at the end of the set. Every per-particle array of the registry is taken in that
/// order; each body's range and each material group's range and model state shrink to the
/// owned particles they held (a body stays one contiguous range, because the owned particles
/// keep their order). Creation ids are kept: they are the particles' global ids.
template <Scheme S>
void keep_particles(State<S>& st, std::span<const std::uint32_t> keep, std::size_t owned) {
  const std::size_t n = st.size();
  require(st.ghosts == 0, "keep_particles", "ghost particles already present", double(st.ghosts),
          "0 (mirror ghosts of symmetry planes are made after the decomposition)");
  require(st.pairs.entries() == 0, "keep_particles", "pair-list entries",
          double(st.pairs.entries()),
          "0 (the decomposition comes before the fixed connectivity is built)");
  require(owned <= keep.size() && std::is_sorted(keep.begin(), keep.begin() + owned),
          "keep_particles", "owned particles", double(owned), "[0, kept], ascending indices");
  for (std::uint32_t i : keep)
    require(i < n, "keep_particles", "particle index", double(i), "[0, particles)");
  for_each_array(st, [&](auto tag, auto& a) {
    if constexpr (decltype(tag)::extent == field::Extent::particle)
      if (a.size() == n) {
        std::remove_reference_t<decltype(a)> out(keep.size());
        for (std::size_t k = 0; k < keep.size(); ++k) out[k] = a[keep[k]];
        a.swap(out);
      }
  });
  // Local start of a global index: the owned particles below it.
  const auto local = [&](std::size_t global) {
    return std::size_t(std::lower_bound(keep.begin(), keep.begin() + owned, global) - keep.begin());
  };
  for (auto& b : st.bodies) {
    b.begin = local(b.begin);
    b.end = local(b.end);
  }
  for_each_group(st.groups, [&](auto& g) {
    const std::size_t gb = g.begin, begin = local(g.begin), end = local(g.end);
    if constexpr (requires { g.state.data; }) {
      std::remove_reference_t<decltype(g.state.data)> out(end - begin);
      for (std::size_t k = begin; k < end; ++k) out[k - begin] = g.state.data[keep[k] - gb];
      g.state.data.swap(out);
    }
    g.begin = begin;
    g.end = end;
  });
  st.ghosts = keep.size() - owned;
  st.pairs = {};
  st.rebuilt_pairs = {};
  st.contact.pairs = {};
  st.contact.invalidate();
  st.list_candidates.invalidate();
}

}  // namespace shatter::solver
