// SPDX-License-Identifier: MIT
// A search whose find takes no accept filter is not a NeighbourSearch (the solver passes one to
// keep bodies apart in fixed connectivity): must not compile. Positive control: with
// SHATTER_COMPILE_CONTROL find takes the filter and the file compiles.
#include "shatter/neighbour/concepts.hpp"

struct NoFilter {
  static constexpr const char* name = "no-filter";
  void build(std::span<const shatter::Vec<2>>, double) {}
#ifdef SHATTER_COMPILE_CONTROL
  template <class Accept>
  void find(std::span<const shatter::Vec<2>>, double, shatter::neighbour::PairList&,
            Accept&&) const {}
#else
  void find(std::span<const shatter::Vec<2>>, double, shatter::neighbour::PairList&) const {}
#endif
};
static_assert(shatter::neighbour::NeighbourSearch<NoFilter, 2>);
