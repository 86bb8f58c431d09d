// SPDX-License-Identifier: MIT
#pragma once
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/observe/global.hpp"

namespace shatter::observe {

/// \brief A set of particles chosen by their creation ids (stable under re-sorting), and their
/// current indices, looked up again whenever the simulation's layout_version() changes.
class ParticleIds {
 public:
  std::vector<std::uint32_t> ids;

  /// The current index of every id, in the order of `ids`; `who` names the observer in the
  /// error raised for an id the simulation does not hold.
  template <class Sim>
  const std::vector<std::size_t>& indices(const Sim& sim, std::string_view who) {
    if (index_.size() != ids.size() || version_ != sim.layout_version()) {
      const auto& ps = sim.particles();
      std::unordered_map<std::uint32_t, std::size_t> where;
      // Owned particles only: a ghost carries the id of the particle it copies.
      for (std::size_t i = 0; i < owned_particles(sim); ++i) where[ps.id[i]] = i;
      index_.clear();
      for (auto id : ids) {
        const auto it = where.find(id);
        require(it != where.end(), who, "particle id", double(id), "ids present in the simulation");
        index_.push_back(it->second);
      }
      version_ = sim.layout_version();
    }
    return index_;
  }
  /// \brief The current index of every id this process owns (in a distributed run the others'
  /// are on other ranks: a sum over them and global_sum give the whole set's), in the order of
  /// `ids`. On one process, indices() without its check.
  template <class Sim>
  const std::vector<std::size_t>& owned_indices(const Sim& sim) {
    if (local_version_ != sim.layout_version() || !local_set_) {
      const auto& ps = sim.particles();
      std::unordered_map<std::uint32_t, std::size_t> where;
      for (std::size_t i = 0; i < owned_particles(sim); ++i) where[ps.id[i]] = i;
      local_.clear();
      for (auto id : ids)
        if (const auto it = where.find(id); it != where.end()) local_.push_back(it->second);
      local_version_ = sim.layout_version();
      local_set_ = true;
    }
    return local_;
  }
  template <class Ar>
  void serialize(Ar& ar) {
    ar(ids, index_, version_);
    if constexpr (Ar::loading) local_set_ = false;
  }

 private:
  std::vector<std::size_t> index_, local_;
  std::size_t version_ = 0, local_version_ = 0;
  bool local_set_ = false;
};

}  // namespace shatter::observe
