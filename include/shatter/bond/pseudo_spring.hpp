// SPDX-License-Identifier: MIT
#pragma once
// Pseudo-springs (Chakraborty & Shaw 2013, IJIE 58, 84; Islam & Shaw 2020, EFM 224, 106760):
// every pair of initial immediate neighbours carries a spring with an interaction factor
// f_ij in [0, 1] that scales W_ij and grad W_ij in every SPH sum of that pair. The springs add
// no stiffness: they only say how much of the SPH interaction a pair keeps ("these springs do
// not provide any extra stiffness in the system but only define the level of interaction
// between the connecting pairs", Islam & Shaw 2020).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "shatter/bond/concepts.hpp"
#include "shatter/core/fields.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/neighbour/pair_list.hpp"
#include "shatter/sph/pair_factor.hpp"

namespace shatter::bond {

/// \brief Pseudo-spring bonds with damage rule `Rule` (MeanDamage or Binary).
template <BondRule Rule>
struct PseudoSpring {
  static constexpr bool enabled = true;
  static constexpr const char* name = "pseudo-spring";
  /// Each particle's damage as the springs read it (float: it feeds f_ij).
  using particle_fields = field::List<field::Damage>;
  Rule rule{};
};

/// \brief A bonded interface between two bodies (chapter section 7.6: SiC-Al springs "active only
/// in tension, with strength set by the weaker material"). The springs join initial immediate
/// neighbours across the interface. A spring acts (f = 1) while its pair is at least as far
/// apart as at t = 0 and is ignored while the pair is closer (compression goes through contact).
/// It breaks for good when the tensile normal stress across it, n . (sigma_i + sigma_j)/2 . n,
/// reaches `strength` (the weaker material's tensile strength) or either particle fails.
struct Interface {
  std::uint16_t body_a = 0, body_b = 0;
  double strength = 0;  ///< [Pa]
};

/// \brief Per-entry spring state, stored only in schemes with bonds.
template <class Real>
struct SpringState {
  using Factor = sph::PairFactor;
  /// Interaction factor per pair-list entry, 16-bit (Factor::value gives f in [0, 1]).
  std::vector<Factor::Stored> f;
  // Interface springs (a subset of the entries): entry index, initial length, strength.
  std::vector<std::uint32_t> iface_entry;
  std::vector<float> iface_r0;
  std::vector<float> iface_strength;
  std::vector<std::uint8_t> iface_broken;
  std::vector<std::uint8_t> initial_count;  ///< springs per particle at t = 0

  /// Calls f(Tag{}, array) for every array, with its tag from core/fields.hpp.
  template <class F>
  void for_each_array(F&& f) {
    each(*this, f);
  }
  template <class F>
  void for_each_array(F&& f) const {
    each(*this, f);
  }

  /// Number of broken springs (each spring is stored from both ends, counted once).
  std::size_t broken() const {
    std::size_t n = 0;
    for (auto v : f) n += v == 0;
    std::size_t iface_off = 0;  // inactive (compressed) interface springs are not broken
    for (std::size_t k = 0; k < iface_entry.size(); ++k)
      iface_off += f[iface_entry[k]] == 0 && !iface_broken[k];
    return (n - iface_off) / 2;
  }

 private:
  template <class Self, class F>
  static void each(Self& s, F& g) {
    g(field::SpringFactor{}, s.f);
    g(field::InitialSprings{}, s.initial_count);
    g(field::InterfaceEntry{}, s.iface_entry);
    g(field::InterfaceLength{}, s.iface_r0);
    g(field::InterfaceStrength{}, s.iface_strength);
    g(field::InterfaceBroken{}, s.iface_broken);
  }
};

/// \brief Updates every factor from the particles' damage: f_k = rule(f_k, D_i, D_j). Gather
/// form over rows; both rows of a pair compute the same symmetric value. Springs between two
/// undamaged particles are left as they are (BondRule). Returns how many entries broke
/// (reached f = 0) in this call.
template <class Rule, class Real>
std::size_t update_springs(const Rule& rule, const neighbour::PairList& pairs,
                           const std::vector<float>& damage, SpringState<Real>& s) {
  using F = sph::PairFactor;
  return parallel_count<std::size_t>(0, pairs.particles(), [&](std::size_t i) {
    std::size_t broke = 0;
    const float Di = damage[i];
    for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
      const float Dj = damage[pairs.index[k]];
      if (s.f[k] == 0 || (Di == 0.0f && Dj == 0.0f)) continue;
      // min: a factor never rises, also not by rounding to 16 bits.
      s.f[k] = std::min(s.f[k], F::pack(rule.factor(F::value(s.f[k]), Di, Dj)));
      broke += s.f[k] == 0;
    }
    return broke;
  });
}

/// \brief Interface springs: tension-only switching and strength failure (see Interface).
template <int Dim, class Real>
void update_interfaces(const Particles<Dim, Real>& ps, const neighbour::PairList& pairs,
                       const std::vector<std::uint32_t>& row_of_entry,
                       const std::vector<float>& damage, SpringState<Real>& s) {
  parallel_for(0, s.iface_entry.size(), [&](std::size_t q) {
    const std::uint32_t k = s.iface_entry[q];
    if (s.iface_broken[q]) {
      s.f[k] = 0;
      return;
    }
    const std::size_t i = row_of_entry[k], j = pairs.index[k];
    const Vec<Dim, Real> xij = ps.x[i] - ps.x[j];
    const Real r = xij.norm();
    const Vec<Dim, Real> n = xij / r;
    const Real sn = n.dot(Real(0.5) * (ps.stress(i) + ps.stress(j)) * n);
    if (sn >= Real(s.iface_strength[q]) || damage[i] >= 1.0f || damage[j] >= 1.0f) {
      s.iface_broken[q] = 1;
      s.f[k] = 0;
      return;
    }
    // r0 is stored as float: a relative 1e-6 allowance keeps a pair at rest at its initial
    // length on the "active" side despite that rounding.
    s.f[k] = r >= Real(s.iface_r0[q]) * Real(1 - 1e-6) ? sph::PairFactor::one : 0;
  });
}

}  // namespace shatter::bond
