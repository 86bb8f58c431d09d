// SPDX-License-Identifier: MIT
#pragma once
// Per-body material groups: each body is one contiguous particle range with one model instance
// and its state array, held per concrete model type so the constitutive update runs without
// dispatch.
#include <cstdint>
#include <span>
#include <tuple>
#include <type_traits>
#include <vector>

#include "shatter/material/set.hpp"

namespace shatter::solver {

/// \brief Per-particle model state; an empty State (elastic) stores nothing at all.
template <class T, bool Empty = std::is_empty_v<T>>
struct StateArray {
  std::vector<T> data;
  T& operator[](std::size_t k) { return data[k]; }
  const T& operator[](std::size_t k) const { return data[k]; }
  void resize(std::size_t n) { data.resize(n); }
  std::size_t bytes_per_particle() const { return sizeof(T); }
  /// Reorder: new local index k takes old local index order[k].
  void permute(std::span<const std::uint32_t> order) {
    std::vector<T> out(data.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = data[order[k]];
    data.swap(out);
  }
};
template <class T>
struct StateArray<T, true> {
  [[no_unique_address]] T one{};
  T& operator[](std::size_t) { return one; }
  const T& operator[](std::size_t) const { return one; }
  void resize(std::size_t) {}
  std::size_t bytes_per_particle() const { return 0; }
  void permute(std::span<const std::uint32_t>) {}
};

/// \brief One body's material: model instance, particle range [begin, end), state.
template <class M>
struct Group {
  M model;
  std::size_t begin = 0, end = 0;
  StateArray<typename M::State> state;
};

template <class Set>
struct GroupTuple;
template <class... Ms>
struct GroupTuple<material::Set<Ms...>> {
  using type = std::tuple<std::vector<Group<Ms>>...>;
};

/// Calls f(group) for every group of every material type.
template <class Tuple, class F>
void for_each_group(Tuple& groups, F&& f) {
  std::apply(
      [&](auto&... vecs) {
        ((([&] {
           for (auto& g : vecs) f(g);
         })()),
         ...);
      },
      groups);
}

}  // namespace shatter::solver
