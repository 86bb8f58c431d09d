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

/// \brief What became of a spring (SpringState::status).
namespace SpringStatus {
/// The rule's factor f in (0, 1], or f = 0 for a spring cut before the run.
inline constexpr std::uint8_t intact = 0;
/// Broken by the rule with failed pairs on: f = 1 closed, f = 0 open.
inline constexpr std::uint8_t failed = 1;
/// Opened past the separation strain: f = 0 for good, the particles meet through contact.
inline constexpr std::uint8_t separated = 2;
}  // namespace SpringStatus

/// \brief Pseudo-spring bonds with damage rule `Rule` (MeanDamage or Binary).
///
/// Failed pairs (`failed_pairs`, on by default): when the rule breaks a spring, the pair does
/// not stop interacting. It becomes a *failed* spring that carries the full SPH interaction
/// (f = 1) while it is closed, r <= r0 (1 + open_strain), and none (f = 0) while it is open; it
/// separates for good once it opens past r > r0 (1 + separation_strain), and from then on the
/// two particles meet only through contact. r0 is the pair's length at t = 0. Springs between
/// bodies (bonded interfaces) keep their own rule.
///
/// Why: a spring breaks when its particles have failed (JH-1: D = 1), and a failed particle
/// already carries only the failed-strength stress: no hydrostatic tension and a deviator
/// bounded by min(alpha P, sigma_f,max) (material/strength/jh1.hpp). Passing that stress through
/// the pair in full while the pair is closed is what the failed-strength model says comminuted
/// ceramic does. Cutting the pair on D = 1 alone removed the compression and shear resistance
/// of the comminuted zone, and failed particles were squeezed out of it (an impact at 800 m/s
/// stopped with a particle at 132 km/s). Separation on opening only is the rule of peridynamic
/// bonds (Silling & Askari 2005: bonds break under stretch, never in compression) and of LAMMPS
/// smd/tlsph's failed pairs (degraded only while in tension, restored on closing); Chakraborty &
/// Shaw's pseudo-spring papers end the interaction when the spring breaks and do not say what
/// carries compression across it afterwards (shared/reference/failed-material-notes.md §1.8,
/// §2.1). The chapter's crack patterns (ring, radial, lateral and rear-spall cracks in fig.
/// 7.13, not a failed block) need cracks that open, which this rule keeps, and a comminuted
/// zone under the projectile that still resists it.
/// With `failed_pairs = false` a broken spring ends the interaction (f = 0 for good).
template <BondRule Rule>
struct PseudoSpring {
  static constexpr bool enabled = true;
  static constexpr const char* name = "pseudo-spring";
  /// Each particle's damage as the springs read it (float: it feeds f_ij).
  using particle_fields = field::List<field::Damage>;
  Rule rule{};
  bool failed_pairs = true;
  /// Tensile strain r / r0 - 1 above which a failed spring is open [-]. 0: any stretch beyond
  /// the initial length opens it (the elastic strain of SiC at its tensile strength is 1.6e-3,
  /// so a spall plane opens at once; the float rest length is allowed a relative 1e-6).
  double open_strain = 0.0;
  /// Tensile strain above which a failed spring separates for good [-]: half its initial
  /// length, well outside the reach of the lattice neighbours it had.
  double separation_strain = 0.5;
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
  std::vector<float> r0;             ///< length of the pair at t = 0 [m]
  std::vector<std::uint8_t> status;  ///< intact, failed or separated (see PseudoSpring)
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

  /// Number of broken springs: separated, or cut without failed pairs (each spring is stored
  /// from both ends, counted once). Failed springs that still carry compression are not broken.
  std::size_t broken() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < f.size(); ++k) n += f[k] == 0 && status[k] != SpringStatus::failed;
    std::size_t iface_off = 0;  // inactive (compressed) interface springs are not broken
    for (std::size_t k = 0; k < iface_entry.size(); ++k)
      iface_off += f[iface_entry[k]] == 0 && !iface_broken[k];
    return (n - iface_off) / 2;
  }
  /// Number of springs the rule has broken that are failed or separated (counted once).
  std::size_t failed() const {
    std::size_t n = 0;
    for (auto v : status) n += v != SpringStatus::intact;
    return n / 2;
  }

 private:
  template <class Self, class F>
  static void each(Self& s, F& g) {
    g(field::SpringFactor{}, s.f);
    g(field::SpringLength{}, s.r0);
    g(field::SpringStatusTag{}, s.status);
    g(field::InitialSprings{}, s.initial_count);
    g(field::InterfaceEntry{}, s.iface_entry);
    g(field::InterfaceLength{}, s.iface_r0);
    g(field::InterfaceStrength{}, s.iface_strength);
    g(field::InterfaceBroken{}, s.iface_broken);
  }
};

/// \brief Updates every factor from the particles' damage: f_k = rule(f_k, D_i, D_j), and the
/// failed springs from the pair's stretch (see PseudoSpring). Gather form over rows; both rows of
/// a pair compute the same symmetric value. Springs between two undamaged particles are left as
/// they are (BondRule). Returns how many entries ended their interaction for good in this call
/// (broken without failed pairs, or separated), which makes new contact pairs.
template <class Rule, int Dim, class Real>
std::size_t update_springs(const PseudoSpring<Rule>& bonds, const Particles<Dim, Real>& ps,
                           const neighbour::PairList& pairs, const std::vector<float>& damage,
                           SpringState<Real>& s) {
  using F = sph::PairFactor;
  // The float rest length is allowed a relative 1e-6 (a pair at rest stays closed).
  const Real open = Real(1) + Real(bonds.open_strain) + Real(1e-6);
  const Real apart = Real(1) + Real(bonds.separation_strain);
  return parallel_count<std::size_t>(0, pairs.particles(), [&](std::size_t i) {
    std::size_t ended = 0;
    const float Di = damage[i];
    for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
      if (s.status[k] == SpringStatus::separated) continue;
      const std::uint32_t j = pairs.index[k];
      if (s.status[k] == SpringStatus::intact) {
        const float Dj = damage[j];
        if (s.f[k] == 0 || (Di == 0.0f && Dj == 0.0f)) continue;
        // min: a factor never rises, also not by rounding to 16 bits.
        const F::Stored f = std::min(s.f[k], F::pack(bonds.rule.factor(F::value(s.f[k]), Di, Dj)));
        // Interface springs (between bodies) keep their own rule (update_interfaces).
        if (f > 0 || !bonds.failed_pairs || ps.body[i] != ps.body[j]) {
          s.f[k] = f;
          ended += f == 0;
          continue;
        }
        s.status[k] = SpringStatus::failed;
      }
      const Real r = (ps.x[i] - ps.x[j]).norm(), r0 = Real(s.r0[k]);
      if (r > apart * r0) {
        s.status[k] = SpringStatus::separated;
        s.f[k] = 0;
        ++ended;
      } else {
        s.f[k] = r > open * r0 ? 0 : F::one;
      }
    }
    return ended;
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
