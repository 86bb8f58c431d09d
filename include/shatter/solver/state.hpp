// SPDX-License-Identifier: MIT
#pragma once
// The solver's state: one registry of every per-particle and per-pair array a scheme keeps.
// Re-sorting, the memory report, field output and (later) checkpoints and halo packing all walk
// it through for_each_array, so none of them keeps a hand-written list of arrays.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "shatter/bond/connectivity.hpp"
#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/contact/candidates.hpp"
#include "shatter/core/fields.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/neighbour/pair_list.hpp"
#include "shatter/solver/material_groups.hpp"
#include "shatter/solver/scheme.hpp"

namespace shatter::solver {

/// \brief What the driver knows of a body after it is added.
template <class Real>
struct BodyInfo {
  std::string name;
  Real spacing = 0, h_ratio = 0;
  std::size_t begin = 0, end = 0;  ///< particle range
  bool rebuilt = false;            ///< all-neighbour list rebuilt every step (sph::PerBody)
  Real rho0 = 0;                   ///< reference density of its material [kg/m^3]
};

namespace detail {
struct NoSprings {
  template <class F>
  void for_each_array(F&&) const {}
};
}  // namespace detail

/// \brief Every array of a scheme S, grouped as the step uses them.
///
/// Per-particle fields beyond the particle set are declared by the policies that need them
/// (`particle_fields` of the correction, viscosity, hourglass and bond policies,
/// core/fields.hpp) plus the
/// solver's own stress factors and plastic work; spring arrays exist only with bonds.
template <Scheme S>
struct State {
  using SchemeT = S;
  static constexpr int dim = S::dim;
  using Real = typename S::Real;
  using ParticleSet = Particles<dim, Real>;
  using Fields = field::Join<
      field::List<field::StressFactor, field::PlasticWork>, field::FieldsOf<typename S::Correction>,
      field::FieldsOf<typename S::Viscosity>, field::FieldsOf<typename S::Hourglass>,
      field::FieldsOf<typename S::ArtificialStress>, field::FieldsOf<typename S::Bonds>>;
  using Springs = std::conditional_t<S::Bonds::enabled, bond::SpringState<Real>, detail::NoSprings>;
  using Groups = typename GroupTuple<typename S::Materials>::type;

  ParticleSet particles;
  field::Store<dim, Real, Fields> fields;
  neighbour::PairList pairs;          ///< interaction list (fixed or rebuilt)
  neighbour::PairList rebuilt_pairs;  ///< sph::PerBody: rows of the bodies that rebuild
  contact::Candidates<Real> contact;  ///< contact candidates (empty without contact)
  /// Ordinary SPH's Verlet candidates (sph::AllNeighbours::skin), from which each step's list
  /// is filtered: a cache, searched again whenever the contact candidates are invalidated.
  contact::Candidates<Real> list_candidates;
  /// The mirror ghosts were made anew since the last neighbour phase: the ghosts' part of the
  /// Verlet candidates is searched again (solver/neighbours.hpp). Set and cleared within a step.
  bool list_ghosts_changed = false;
  [[no_unique_address]] Springs springs;  ///< spring factors per entry (bonds only)
  std::vector<std::uint32_t> entry_row;   ///< row of each entry (bonded interfaces only)
  Groups groups;                          ///< material groups with their model state
  std::vector<BodyInfo<Real>> bodies;
  std::vector<Real> spacing;  ///< lattice spacing per body [m]
  std::vector<bond::Interface> interfaces;
  /// Ghost particles at the end of the particle set (mirror images across symmetry planes):
  /// particles [owned(), size()) have no rows, no material and no body range of their own.
  std::size_t ghosts = 0;

  /// Whether the scheme stores field Tag.
  template <class Tag>
  static constexpr bool has = field::Store<dim, Real, Fields>::template has<Tag>;
  template <class Tag>
  auto& get() {
    return fields.template get<Tag>();
  }
  template <class Tag>
  const auto& get() const {
    return fields.template get<Tag>();
  }
  std::size_t size() const { return particles.size(); }
  std::size_t owned() const { return particles.size() - ghosts; }
};

/// \brief Calls f(Tag{}, array) for every array of a state, const or not (particle set, policy
/// fields, spring arrays, pair lists as field::InteractionList / ContactList with their offsets and
/// indices in turn, and each material group's model state as field::ModelState<M>).
template <class St, class F>
requires std::is_same_v<std::remove_const_t<St>, State<typename St::SchemeT>>
void for_each_array(St& st, F&& f) {
  using S = typename St::SchemeT;
  st.particles.for_each_array(f);
  st.fields.for_each(f);
  st.springs.for_each_array(f);
  if constexpr (S::Bonds::enabled) f(field::EntryRow{}, st.entry_row);
  // Each list's entries in one of its two layouts (neighbour::PairList), the other empty.
  for (auto* pl : {&st.pairs, &st.rebuilt_pairs}) {
    f(field::InteractionList{}, pl->offset);
    f(field::InteractionList{}, pl->wide);
    f(field::InteractionListPacked{}, pl->step);
  }
  f(field::ContactList{}, st.contact.pairs.offset);
  f(field::ContactList{}, st.contact.pairs.wide);
  f(field::ContactListPacked{}, st.contact.pairs.step);
  for_each_group(st.groups, [&](auto& g) {
    using M = std::decay_t<decltype(g.model)>;
    if constexpr (!std::is_empty_v<typename M::State>) f(field::ModelState<M>{}, g.state.data);
  });
}

/// \brief Writes or reads (archive::Writer / Reader) every array of the registry, each under its
/// label, with the ghost count and the contact candidates' search bookkeeping: the whole state a
/// step reads. Read back, the particle arrays are checked against one another (one length, the
/// particles and ghosts) and the pair lists against the particle count, so a state that does not
/// fit is refused before a step indexes it.
template <class Ar, Scheme S>
void serialize_state(Ar& ar, State<S>& st) {
  ar.label("ghost count");
  ar(st.ghosts);
  for_each_array(st, [&](auto tag, auto& a) {
    ar.label(decltype(tag)::label);
    ar(a);
  });
  ar.label("contact candidates");
  ar(st.contact);
  if constexpr (S::Bonds::enabled) {
    ar.label("spring rest length table");
    ar(st.springs.r0_table);
  }
  if constexpr (Ar::loading) {
    // Ordinary SPH's Verlet candidates are a cache of the positions they were searched at, not
    // part of the state: searched again at the next step (the list filtered from them is the
    // same either way, so a restarted run stays bit for bit the uninterrupted one).
    st.list_candidates.invalidate();  // on reading only
    ar.label("the restored state's consistency");
    const std::size_t n = st.particles.size();
    if (st.ghosts > n) ar.fail("more ghosts than particles");
    // The pair lists first: the checks below count their entries (PairList::entries() reads the
    // last offset; the fuzzer's finding: a restored list without offsets).
    for (const auto* pl : {&st.pairs, &st.rebuilt_pairs, &st.contact.pairs}) {
      const std::size_t rows = pl->offset.size();
      // Its entries in one layout (neighbour::PairList): the other empty.
      if (pl->offset.empty() || (!pl->wide.empty() && !pl->step.empty()) ||
          pl->offset.back() != (pl->packed() ? pl->step.size() : pl->wide.size()) ||
          (rows != 1 && rows != n + 1 && rows != st.owned() + 1) ||
          !std::is_sorted(pl->offset.begin(), pl->offset.end()))
        ar.fail("a pair list whose rows do not fit the particles");
      for (std::size_t i = 0; i + 1 < rows; ++i)
        for (std::uint32_t k = pl->begin(i); k < pl->end(i); ++k) {
          const std::int64_t j = pl->packed() ? std::int64_t(i) + pl->step[k] : pl->wide[k];
          if (j < 0 || j >= std::int64_t(n))
            ar.fail("a pair list naming a particle that does not exist");
        }
    }
    for_each_array(st, [&](auto tag, auto& a) {
      using Tag = decltype(tag);
      if constexpr (Tag::extent == field::Extent::particle)
        if (!a.empty() && a.size() != n)
          ar.fail(fmt::format("array {} has {} values for {} particles", Tag::label, a.size(), n));
      if constexpr (Tag::extent == field::Extent::entry)
        if (!a.empty() && a.size() != st.pairs.entries())
          ar.fail(fmt::format("array {} has {} values for {} pair-list entries", Tag::label,
                              a.size(), st.pairs.entries()));
    });
    // Every particle's body exists, and a body's particles lie in its range (the health check
    // and the material groups index by it; the fuzzer's finding).
    for (std::size_t i = 0; i < st.particles.body.size(); ++i) {
      const std::size_t b = st.particles.body[i];
      if (b >= st.bodies.size() ||
          (i < st.owned() && (i < st.bodies[b].begin || i >= st.bodies[b].end)))
        ar.fail("a particle of a body that does not exist or does not hold it");
    }
    for_each_group(st.groups, [&](auto& g) {
      bool fits = g.end <= st.owned() && g.begin <= g.end;
      if constexpr (requires { g.state.data; })  // models with a state of their own
        fits = fits && (g.state.data.empty() || g.state.data.size() == g.end - g.begin);
      if (!fits) ar.fail("a material group's state that does not fit its particle range");
    });
    if constexpr (S::Bonds::enabled) {
      const auto& sp = st.springs;
      const std::size_t m = sp.iface_entry.size();
      bool ok = true;
      for_each_array(st, [&](auto tag, auto& a) {
        using Tag = decltype(tag);
        if constexpr (Tag::extent == field::Extent::interface)
          ok = ok && a.size() == field::values_per_spring<Tag, S::dim> * m;
      });
      for (std::size_t k = 0; ok && k < m; ++k)
        ok = sp.iface_entry[k] < st.pairs.entries() && sp.iface_first[k] < m &&
             (sp.iface_mate[k] < m || sp.iface_mate[k] == std::uint32_t(-1));  // -1: no mate
      if (!ok) ar.fail("interface springs that do not fit the pair list");
      if (!sp.f.empty() && sp.r0.empty() == sp.r0_code.empty())
        ar.fail("spring rest lengths neither or both coded and stored per entry");
      for (std::uint8_t c : sp.r0_code)
        if (c >= sp.r0_table.size()) ar.fail("a spring rest length code outside its table");
      for (std::uint32_t r : st.entry_row)
        if (r >= n) ar.fail("an entry row naming a particle that does not exist");
    }
    if (!st.contact.added_fit(st.contact.pairs.particles(), n))
      ar.fail("a contact pair added after a broken spring naming a particle that does not exist");
  }
}

/// \brief Heap bytes of every array of the state (capacity, not size).
template <Scheme S>
std::size_t state_bytes(State<S>& st) {
  std::size_t n = 0;
  for_each_array(st, [&](auto, auto& a) { n += a.capacity() * sizeof(a[0]); });
  return n;
}

namespace detail {
template <class T>
void reorder(std::span<const std::uint32_t> order, std::vector<T>& f) {
  std::vector<T> out(f.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = f[order[k]];
  f.swap(out);
}
}  // namespace detail

/// \brief Re-sorts the particles: new index k takes old index order[k]. Every per-particle
/// array of the registry moves with them; model states move inside their group (a body stays
/// one contiguous range, so `order` must map each body's range onto itself); with fixed
/// connectivity the interaction list and every per-entry array (spring factors, interface
/// springs) are carried to the new indices, each row again in ascending order, so springs keep
/// their pairs and their damage across a re-sort. The contact candidates are invalidated.
template <Scheme S>
void permute(State<S>& st, std::span<const std::uint32_t> order) {
  const std::size_t n = st.size();
  for_each_array(st, [&](auto tag, auto& a) {
    if constexpr (decltype(tag)::extent == field::Extent::particle)
      if (a.size() == n) detail::reorder(order, a);
  });
  for_each_group(st.groups, [&](auto& g) {
    std::vector<std::uint32_t> local(g.end - g.begin);
    for (std::size_t k = g.begin; k < g.end; ++k)
      local[k - g.begin] = order[k] - static_cast<std::uint32_t>(g.begin);
    g.state.permute(local);
  });
  st.contact.invalidate();
  st.list_candidates.invalidate();
  if constexpr (S::Interaction::fixed) {
    if (st.pairs.particles() != n || st.pairs.entries() == 0) return;
    std::vector<std::uint32_t> where(n);  // old index -> new index
    for (std::size_t k = 0; k < n; ++k) where[order[k]] = std::uint32_t(k);
    // New entry e comes from old entry from[e]: rows in the new particle order, each sorted by
    // its neighbours' new indices.
    neighbour::PairList out;
    out.offset.assign(n + 1, 0);
    std::uint32_t* const dst = out.wide_entries(st.pairs.entries());
    const neighbour::Entries nb(st.pairs);
    std::vector<std::uint32_t> from(st.pairs.entries());
    for (std::size_t k = 0; k < n; ++k)
      out.offset[k + 1] = out.offset[k] + (st.pairs.end(order[k]) - st.pairs.begin(order[k]));
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t b = st.pairs.begin(order[k]), e = st.pairs.end(order[k]);
      std::uint32_t* f = from.data() + out.offset[k];
      std::iota(f, f + (e - b), b);
      const std::size_t i = order[k];
      std::sort(f, f + (e - b), [&](std::uint32_t p, std::uint32_t q) {
        return where[nb(i, p)] < where[nb(i, q)];
      });
      for (std::uint32_t q = 0; q < e - b; ++q) dst[out.offset[k] + q] = where[nb(i, f[q])];
    }
    out.pack();
    st.pairs = std::move(out);
    for_each_array(st, [&](auto tag, auto& a) {
      if constexpr (decltype(tag)::extent == field::Extent::entry)
        if (a.size() == from.size()) detail::reorder(from, a);
    });
    if constexpr (S::Bonds::enabled) {
      std::vector<std::uint32_t> to(from.size());  // old entry -> new entry
      for (std::size_t e = 0; e < from.size(); ++e) to[from[e]] = std::uint32_t(e);
      auto& sp = st.springs;
      for (auto& e : sp.iface_entry) e = to[e];
      if (!st.entry_row.empty())
        for (std::size_t k = 0; k < n; ++k)
          for (std::uint32_t e = st.pairs.begin(k); e < st.pairs.end(k); ++e)
            st.entry_row[e] = std::uint32_t(k);
      // The interface springs in increasing entry order again (a row's springs consecutive, as
      // bond::link_interface_springs and a migration's records read them), their links anew.
      const std::size_t m = sp.iface_entry.size();
      if (m > 0) {
        std::vector<std::uint32_t> by_entry(m);
        std::iota(by_entry.begin(), by_entry.end(), 0u);
        std::sort(by_entry.begin(), by_entry.end(), [&](std::uint32_t p, std::uint32_t q) {
          return sp.iface_entry[p] < sp.iface_entry[q];
        });
        for_each_array(st, [&](auto tag, auto& a) {
          using Tag = decltype(tag);
          if constexpr (Tag::extent == field::Extent::interface) {
            constexpr std::size_t w = field::values_per_spring<Tag, S::dim>;
            auto old = a;
            for (std::size_t q = 0; q < m; ++q)
              for (std::size_t c = 0; c < w; ++c) a[q * w + c] = old[by_entry[q] * w + c];
          }
        });
        bond::link_interface_springs(st.pairs, st.entry_row, sp);
      }
    }
  }
}

}  // namespace shatter::solver
