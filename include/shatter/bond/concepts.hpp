// SPDX-License-Identifier: MIT
#pragma once
#include <concepts>

namespace shatter::bond {

/// \brief A bond model on the fixed connectivity. `enabled` = false (NoBonds) means the scheme
/// stores no spring arrays and does no spring work.
template <class B>
concept Bonds = requires {
  { B::enabled } -> std::convertible_to<bool>;
};

/// \brief No pseudo-springs: every pair interacts with f_ij = 1; nothing stored.
struct NoBonds {
  static constexpr bool enabled = false;
};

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

}  // namespace shatter::bond
