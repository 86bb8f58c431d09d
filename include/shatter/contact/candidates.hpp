// SPDX-License-Identifier: MIT
#pragma once
// The candidate pairs of contact, kept as a Verlet list.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/neighbour/pair_list.hpp"

namespace shatter::contact {

/// \brief Contact candidates: pairs within (1 + skin) spacings, searched again only when some
/// particle may have moved skin/2 spacings since the last search (then no pair can have come
/// within one spacing unseen), or after invalidate() (springs broke: new fragment pairs; or
/// particles were re-sorted: the list holds old indices). The penalty force acts only below one
/// spacing, so the result is that of a search every step; in a solid a particle moves ~1% of a
/// spacing per step, so the search runs every few tens of steps. The displacement since the
/// last search is bounded by the sum over steps of dt max_i |v_i| (the drift moves x by dt v),
/// which needs no copy of the positions.
template <class Real>
class Candidates {
 public:
  neighbour::PairList pairs;

  /// The next update() searches whatever the displacement bound says.
  void invalidate() { stale_ = true; }
  /// How many times the candidates were searched.
  std::size_t searches() const { return searches_; }

  /// \brief Adds this step's displacement bound and searches when needed. `search` is a
  /// neighbour search (built over x with a radius of at least `built_radius` when
  /// `search_built`, else built here); `spacing` the largest body spacing [m]; `skin` in
  /// spacings; `accept(i, j)` says whether a pair closer than the search radius may touch.
  template <class Search, int Dim, class Accept>
  void update(Search& search, bool search_built, Real built_radius, const Particles<Dim, Real>& ps,
              Real spacing, Real skin, Real dt, Accept&& accept) {
    const Real s = skin * spacing, rc = spacing + s;
    bool need = stale_;
    if (!need) {
      const Real v2 = parallel_min<Real>(0, ps.size(), Real(0),
                                         [&](std::size_t i) { return -ps.v[i].squaredNorm(); });
      travel_ += dt * std::sqrt(-v2);
      need = Real(2) * travel_ >= s;
    }
    if (!need) return;
    const std::span<const Vec<Dim, Real>> x(ps.x);
    if (!search_built || rc > built_radius) search.build(x, std::max(rc, built_radius));
    search.find(x, rc, pairs, [&](std::uint32_t i, std::uint32_t j, Real) { return accept(i, j); });
    travel_ = 0;
    stale_ = false;
    ++searches_;
  }

  /// \brief No candidates at all (one body whose pairs all interact): an empty row per particle.
  void set_none(std::size_t n) {
    if (pairs.offset.size() != n + 1) pairs.offset.assign(n + 1, 0);
    pairs.index.clear();
  }

  /// The search bookkeeping (checkpoints; the pairs are in the state registry).
  template <class Ar>
  void serialize(Ar& ar) {
    ar(travel_, searches_, stale_);
  }

 private:
  Real travel_ = 0;  // bound on any particle's displacement since the last search [m]
  std::size_t searches_ = 0;
  bool stale_ = true;
};

}  // namespace shatter::contact
