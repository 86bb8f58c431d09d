// SPDX-License-Identifier: MIT
#pragma once
// Pseudo-springs on a fixed interaction list: one spring per entry, and the bonded-interface
// springs between bodies.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/neighbour/pair_list.hpp"

namespace shatter::bond {

/// \brief The interface joining bodies a and b, or nullptr.
inline const Interface* find_interface(const std::vector<Interface>& faces, std::uint16_t a,
                                       std::uint16_t b) {
  for (const auto& f : faces)
    if ((f.body_a == a && f.body_b == b) || (f.body_a == b && f.body_b == a)) return &f;
  return nullptr;
}

/// \brief Springs for every entry of the fixed list `pairs` at full interaction, the count of
/// springs per particle at t = 0, and the interface springs (entries joining two bodies bonded
/// by `faces`) with their rest lengths and strengths. `entry_row` gets the row of every entry
/// when there are interfaces (their update needs it), and stays empty otherwise.
template <int Dim, class Real>
void init_springs(const Particles<Dim, Real>& ps, const neighbour::PairList& pairs,
                  const std::vector<Interface>& faces, SpringState<Real>& s,
                  std::vector<std::uint32_t>& entry_row) {
  s = SpringState<Real>{};
  s.f.assign(pairs.entries(), sph::PairFactor::one);
  s.status.assign(pairs.entries(), SpringStatus::intact);
  s.r0.resize(pairs.entries());
  s.initial_count.resize(ps.size());
  entry_row.clear();
  if (!faces.empty()) entry_row.resize(pairs.entries());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    s.initial_count[i] = std::uint8_t(std::min<std::uint32_t>(255, pairs.end(i) - pairs.begin(i)));
    for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k)
      s.r0[k] = float((ps.x[i] - ps.x[pairs.index[k]]).norm());
    if (faces.empty()) continue;
    for (std::uint32_t k = pairs.begin(i); k < pairs.end(i); ++k) {
      const std::uint32_t j = pairs.index[k];
      entry_row[k] = std::uint32_t(i);
      if (ps.body[i] == ps.body[j]) continue;
      const Interface* f = find_interface(faces, ps.body[i], ps.body[j]);
      s.iface_entry.push_back(k);
      s.iface_r0.push_back(float((ps.x[i] - ps.x[j]).norm()));
      s.iface_strength.push_back(float(f ? f->strength : 0.0));
      s.iface_broken.push_back(0);
    }
  }
}

}  // namespace shatter::bond
