// SPDX-License-Identifier: MIT
#pragma once
#include <concepts>
#include <type_traits>

namespace shatter::bond {

/// \brief The rule that turns the two particles' damage into the spring's interaction factor.
///
/// `factor(f_old, D_i, D_j)` returns the new f_ij in [0, 1] from the previous one and the
/// particles' damage D in [0, 1]. It must be symmetric in (D_i, D_j) — both rows of the pair
/// list compute it and must agree — never exceed f_old (damage is irreversible), and leave a
/// spring between two undamaged particles (D_i = D_j = 0) as it is (the update skips those).
/// A spring with f = 0 is broken: the pair no longer interacts and meets only through contact.
template <class R>
concept BondRule = requires(const R& r, float f, double Di, double Dj) {
  { R::name } -> std::convertible_to<const char*>;
  { r.factor(f, Di, Dj) } -> std::convertible_to<float>;
};

/// \brief No pseudo-springs: every pair interacts with f_ij = 1; nothing stored.
struct NoBonds {
  static constexpr bool enabled = false;
  static constexpr const char* name = "none";
};

/// \brief A bond model on the fixed connectivity: `enabled`, `name`, and when enabled a `rule`
/// member that is a BondRule. `enabled` = false (NoBonds) means the scheme stores no spring
/// arrays and does no spring work.
// Kept by hand: clang-format 14 mangles a conjunction of requires-expressions.
// clang-format off
template <class B>
concept Bonds = requires {
  { B::enabled } -> std::convertible_to<bool>;
  { B::name } -> std::convertible_to<const char*>;
} && (!B::enabled || requires(const B& b) { requires BondRule<std::decay_t<decltype(b.rule)>>; });
// clang-format on

}  // namespace shatter::bond
