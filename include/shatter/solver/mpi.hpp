// SPDX-License-Identifier: MIT
#pragma once
// The MPI communication policy (optional: this header alone needs <mpi.h>; CMake target
// shatter::mpi, -DSHATTER_MPI=ON). A scheme takes it as `using Communication = solver::Mpi;`.
//
// What it does (solver/communication.hpp names the points where the step calls it):
//   decompose            once, in Simulation::initialise, before the fixed connectivity is
//                        built: every rank has built the same whole scene; recursive coordinate
//                        bisection by particle count (solver/decomposition.hpp) gives each rank
//                        its particles; the other ranks' particles within the halo reach of
//                        them become its ghosts, at the end of its particle set; the state is
//                        cut down to both. Creation ids are the global ids.
//   exchange_kinematics  after the first half kick, and
//   refresh              after the material update: every per-particle array of the state
//                        registry of the ghosts, from their owners (point-to-point, one message
//                        per neighbouring rank and direction);
//   min, sum, any        global reductions; a sum gathers every rank's value and adds them in
//                        rank order, so every rank gets the same bits (an MPI_Allreduce may
//                        give different ranks different roundings, and a time step or a
//                        stability ratio must agree on all of them).
//
// The decomposition is Lagrangian and static: a particle stays on its rank for the whole run,
// and the halo is chosen once, at t = 0, with a margin beyond the reach the step needs (the
// fixed connectivity radius, the contact search radius). Fixed connectivity never changes, so
// its pairs stay within the halo; contact pairs form between particles that move towards each
// other, so every exchange checks that no particle has moved more than half the margin from
// where it started (two particles then cannot have closed more than the margin), and stops the
// run with a message naming the margin when one has. Not yet: migration and re-balancing, bodies
// that rebuild their neighbour list every step (sph::PerBody with ListKind::all, ordinary SPH),
// bonded interfaces, symmetry planes; each is refused with a message where it would enter.
// Checkpoints: one file a rank (io::write_checkpoint with a path of the rank's own), restarted on
// as many ranks (serialize_layout); on another rank count they are refused.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "shatter/core/archive.hpp"
#include "shatter/core/error.hpp"
#include "shatter/solver/decomposition.hpp"
#include "shatter/solver/state.hpp"

namespace shatter::solver {

namespace detail {
inline void mpi_check(int rc, const char* call) {
  if (rc != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw Error(fmt::format("{} failed: {}", call, std::string(text, std::size_t(len))));
  }
}
}  // namespace detail

/// \brief MPI_Init on construction (threads funnelled: OpenMP loops between the calls) and
/// MPI_Finalize on destruction, when MPI was not initialised already. Make one at the top of
/// main().
class MpiEnvironment {
 public:
  MpiEnvironment(int& argc, char**& argv) {
    int done = 0;
    MPI_Initialized(&done);
    if (done) return;
    int provided = 0;
    detail::mpi_check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided),
                      "MPI_Init_thread");
    owner_ = true;
  }
  MpiEnvironment(const MpiEnvironment&) = delete;
  MpiEnvironment& operator=(const MpiEnvironment&) = delete;
  ~MpiEnvironment() {
    int done = 0;
    MPI_Finalized(&done);
    if (owner_ && !done) MPI_Finalize();
  }

 private:
  bool owner_ = false;
};

/// \brief The communication policy of a run over the ranks of an MPI communicator (see the
/// file comment). Parameters: `comm` (default MPI_COMM_WORLD) and `halo_margin` [m], the reach
/// of the halo beyond what the step needs: twice the farthest any particle may travel in the run
/// (a flyer-plate scene: the impact velocity times the end time is enough, since no two
/// particles close faster than the impact velocity).
class Mpi {
 public:
  static constexpr bool enabled = true;
  static constexpr const char* name = "mpi";

  MPI_Comm comm = MPI_COMM_WORLD;
  double halo_margin = 0;  ///< [m]

  int rank() const {
    int r = 0;
    detail::mpi_check(MPI_Comm_rank(comm, &r), "MPI_Comm_rank (make a solver::MpiEnvironment)");
    return r;
  }
  int ranks() const {
    int p = 1;
    detail::mpi_check(MPI_Comm_size(comm, &p), "MPI_Comm_size (make a solver::MpiEnvironment)");
    return p;
  }

  template <class T>
  T min(T local) const {
    const std::vector<T> all = gather_values(local);
    return *std::min_element(all.begin(), all.end());
  }
  template <class T>
  T sum(T local) const {
    const std::vector<T> all = gather_values(local);
    T s = T(0);
    for (const T& v : all) s += v;  // rank order: the same on every rank
    return s;
  }
  bool any(bool local) const {
    int v = local ? 1 : 0, out = 0;
    detail::mpi_check(MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_LOR, comm), "MPI_Allreduce");
    return out != 0;
  }
  /// Every rank's `local` values, concatenated in rank order (on every rank).
  template <class T>
  std::vector<T> gather(const std::vector<T>& local) const {
    static_assert(archive::flat<T>, "Mpi::gather: values sent as their bytes");
    const double t0 = MPI_Wtime();
    const int p = ranks();
    const int bytes = int(local.size() * sizeof(T));
    std::vector<int> counts(static_cast<std::size_t>(p)), displs(static_cast<std::size_t>(p));
    detail::mpi_check(MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm),
                      "MPI_Allgather");
    std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
    std::vector<T> all(std::size_t(displs.back() + counts.back()) / sizeof(T));
    detail::mpi_check(MPI_Allgatherv(local.data(), bytes, MPI_BYTE, all.data(), counts.data(),
                                     displs.data(), MPI_BYTE, comm),
                      "MPI_Allgatherv");
    ++reductions_;
    reduce_seconds_ += MPI_Wtime() - t0;
    return all;
  }

  /// \brief Cuts the whole state every rank has built down to this rank's particles and halo
  /// (see the file comment). `reach` [m]: the distance within which the step pairs particles
  /// (fixed connectivity, contact candidates); the halo reaches `reach + halo_margin`.
  template <Scheme S>
  void decompose(State<S>& st, typename S::Real reach) {
    using Real = typename S::Real;
    const int p = ranks(), r = rank();
    require(st.ghosts == 0, "Mpi", "symmetry planes (mirror ghosts) under MPI", double(st.ghosts),
            "none yet (not implemented)");
    for (const auto& b : st.bodies)
      require(!b.rebuilt, b.name, "a neighbour list rebuilt every step under MPI", 1,
              "fixed connectivity only (migration is not implemented)");
    require(st.interfaces.empty(), "Mpi", "bonded interfaces under MPI",
            double(st.interfaces.size()), "none yet (not implemented)");
    require(halo_margin >= 0 && std::isfinite(halo_margin), "Mpi", "halo margin", halo_margin,
            "[0, inf)", "m");
    const auto& x = st.particles.x;
    // Every rank must start from the same whole scene: compare a checksum of the positions.
    double check = 0;
    for (const auto& xi : x) check += xi.template cast<double>().sum();
    const std::vector<double> checks = gather(std::vector<double>{check, double(x.size())});
    for (int q = 0; q < p; ++q)
      require(
          checks[2 * std::size_t(q)] == check && checks[2 * std::size_t(q) + 1] == double(x.size()),
          "Mpi", "the scene rank " + std::to_string(q) + " built", checks[2 * std::size_t(q) + 1],
          fmt::format("the same particles as rank {} ({})", r, x.size()));
    const std::span<const Vec<S::dim, Real>> xs(x);
    const std::vector<int> owner = bisect_by_count(xs, p);
    std::vector<std::uint32_t> keep;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      if (owner[i] == r) keep.push_back(i);
    const std::size_t owned = keep.size();
    const std::vector<std::uint32_t> ghosts =
        halo_of(xs, std::span<const int>(owner), r, reach + Real(halo_margin));
    keep.insert(keep.end(), ghosts.begin(), ghosts.end());
    // What each rank needs from each other: counts, then the global indices (in its ghost order).
    std::vector<int> want(std::size_t(p), 0), give(std::size_t(p), 0);
    for (auto g : ghosts) ++want[std::size_t(owner[g])];
    detail::mpi_check(MPI_Alltoall(want.data(), 1, MPI_INT, give.data(), 1, MPI_INT, comm),
                      "MPI_Alltoall");
    std::vector<int> wdispl(static_cast<std::size_t>(p)), gdispl(static_cast<std::size_t>(p));
    std::exclusive_scan(want.begin(), want.end(), wdispl.begin(), 0);
    std::exclusive_scan(give.begin(), give.end(), gdispl.begin(), 0);
    std::vector<std::uint32_t> asked(std::size_t(gdispl.back() + give.back()));
    detail::mpi_check(MPI_Alltoallv(ghosts.data(), want.data(), wdispl.data(), MPI_UINT32_T,
                                    asked.data(), give.data(), gdispl.data(), MPI_UINT32_T, comm),
                      "MPI_Alltoallv");
    peers_.clear();
    for (int q = 0; q < p; ++q) {
      if (q == r || (want[std::size_t(q)] == 0 && give[std::size_t(q)] == 0)) continue;
      Peer peer;
      peer.rank = q;
      peer.recv_begin = owned + std::size_t(wdispl[std::size_t(q)]);
      peer.recv_count = std::size_t(want[std::size_t(q)]);
      for (int k = 0; k < give[std::size_t(q)]; ++k) {
        const std::uint32_t g = asked[std::size_t(gdispl[std::size_t(q)] + k)];
        const auto it = std::lower_bound(keep.begin(), keep.begin() + std::ptrdiff_t(owned), g);
        require(it != keep.begin() + std::ptrdiff_t(owned) && *it == g, "Mpi",
                "a ghost asked of this rank", double(g), "a particle it owns");
        peer.send.push_back(std::uint32_t(it - keep.begin()));
      }
      peers_.push_back(std::move(peer));
    }
    scene_ranges_.clear();
    for (const auto& b : st.bodies) scene_ranges_.emplace_back(b.begin, b.end);
    keep_particles(st, std::span<const std::uint32_t>(keep), owned);
    x0_.resize(owned * std::size_t(S::dim));
    for (std::size_t i = 0; i < owned; ++i)
      for (int d = 0; d < S::dim; ++d)
        x0_[i * S::dim + std::size_t(d)] = double(st.particles.x[i][d]);
    travel_limit_ = 0.5 * halo_margin;
    decomposed_ = true;
  }

  template <Scheme S>
  void exchange_kinematics(State<S>& st) {
    if (!decomposed_) return;
    check_travel(st);
    exchange(st);
  }
  template <Scheme S>
  void refresh(State<S>& st) {
    if (decomposed_) exchange(st);
  }

  /// \brief The ghosts' values of one per-particle array from their owners (a field a phase
  /// computes between the two exchange points: the Riemann dissipation's power-method mode).
  template <class T>
  void exchange_array(std::vector<T>& a) {
    if (decomposed_) transfer([&](auto&& f) { f(a); });
  }

  /// Bytes this rank has sent in halo exchanges since the decomposition.
  std::uint64_t bytes_sent() const { return bytes_sent_; }
  /// Halo exchanges since the decomposition (two a step, and one per power iteration of the
  /// Riemann dissipation's step bound).
  std::uint64_t exchanges() const { return exchanges_; }
  /// Wall time this rank spent in halo exchanges (packing, waiting, unpacking) [s].
  double exchange_seconds() const { return exchange_seconds_; }
  /// Global reductions and gathers (each an MPI_Allgather pair) and the time in them [s]: a
  /// reduction waits for the slowest rank, so this also holds the load imbalance.
  std::uint64_t reductions() const { return reductions_; }
  double reduce_seconds() const { return reduce_seconds_; }
  /// Ghost particles this rank holds.
  std::size_t ghosts() const {
    std::size_t g = 0;
    for (const auto& p : peers_) g += p.recv_count;
    return g;
  }
  /// Ranks this one exchanges ghosts with.
  std::size_t peers() const { return peers_.size(); }
  /// The whole scene's body ranges at the decomposition (empty before).
  const std::vector<std::pair<std::size_t, std::size_t>>& scene_ranges() const {
    return scene_ranges_;
  }

  /// \brief The decomposition in a checkpoint (one file a rank, written by every rank): the
  /// rank and rank count (a checkpoint restarts on as many ranks, each reading its own file),
  /// the peers and their send lists, the ranges of the rank's bodies and material groups, the
  /// start positions of the travel check and the tallies. Read back before the state registry,
  /// into a simulation that holds the whole scene (bodies added, not initialised).
  template <class Ar, Scheme S>
  void serialize_layout(Ar& ar, State<S>& st) {
    int r = ranks() > 1 ? rank() : 0, p = ranks();
    const int here_r = r, here_p = p;
    ar(p, r);
    if constexpr (Ar::loading)
      if (p != here_p || r != here_r)
        ar.fail(fmt::format("it is rank {} of {} ranks' checkpoint; this is rank {} of {}", r, p,
                            here_r, here_p));
    ar(decomposed_, halo_margin, x0_, travel_limit_, bytes_sent_, exchanges_);
    std::uint64_t peers = peers_.size();
    ar(peers);
    if constexpr (Ar::loading) peers_.assign(peers, Peer{});
    for (auto& peer : peers_) ar(peer.rank, peer.send, peer.recv_begin, peer.recv_count);
    std::vector<std::size_t> ranges;  // bodies' then groups' local [begin, end)
    for (const auto& b : st.bodies) ranges.insert(ranges.end(), {b.begin, b.end});
    for_each_group(st.groups, [&](auto& g) { ranges.insert(ranges.end(), {g.begin, g.end}); });
    const std::size_t count = ranges.size();
    std::vector<std::size_t> scene;
    for (const auto& [b, e] : scene_ranges_) scene.insert(scene.end(), {b, e});
    ar(ranges, scene);
    if constexpr (Ar::loading) {
      if (ranges.size() != count || scene.size() % 2 != 0)
        ar.fail("a decomposition with other bodies or material groups");
      std::size_t k = 0;
      for (auto& b : st.bodies) b.begin = ranges[k++], b.end = ranges[k++];
      for_each_group(st.groups, [&](auto& g) { g.begin = ranges[k++], g.end = ranges[k++]; });
      scene_ranges_.clear();
      for (std::size_t q = 0; q < scene.size(); q += 2)
        scene_ranges_.emplace_back(scene[q], scene[q + 1]);
    }
  }

 private:
  struct Peer {
    int rank = 0;
    std::vector<std::uint32_t> send;  // local indices of owned particles, in its ghost order
    std::size_t recv_begin = 0, recv_count = 0;  // its particles' ghost range here
    std::vector<unsigned char> out, in;
  };

  template <class T>
  std::vector<T> gather_values(T local) const {
    return gather(std::vector<T>{local});
  }

  template <Scheme S>
  void check_travel(const State<S>& st) {
    double far = 0;
    for (std::size_t i = 0; i < st.owned(); ++i) {
      double d2 = 0;
      for (int d = 0; d < S::dim; ++d) {
        const double u = double(st.particles.x[i][d]) - x0_[i * S::dim + std::size_t(d)];
        d2 += u * u;
      }
      far = std::max(far, d2);
    }
    far = std::sqrt(-min(-far));
    if (far > travel_limit_)
      throw HealthError(fmt::format(
          "MPI halo: a particle has moved {:.4g} m from where it started, more than half the "
          "halo margin ({:.4g} m), so a contact pair across ranks could be missed; the "
          "decomposition is static (no migration yet): raise Mpi::halo_margin (--halo-margin) "
          "to at least twice the travel",
          far, travel_limit_));
  }

  template <Scheme S>
  void exchange(State<S>& st) {
    const std::size_t n = st.size();
    transfer([&](auto&& f) {
      for_each_array(st, [&](auto tag, auto& a) {
        if constexpr (decltype(tag)::extent == field::Extent::particle)
          if (a.size() == n) f(a);
      });
    });
  }

  /// Sends the owned particles' values of the arrays `visit(f)` hands to f (in the same order
  /// on every rank) to the ranks that hold them as ghosts, and writes what arrives into the
  /// ghosts: one message per neighbouring rank and direction.
  template <class Visit>
  void transfer(Visit&& visit) {
    const double t0 = MPI_Wtime();
    std::size_t per_particle = 0;
    visit([&](auto& a) {
      using T = typename std::remove_reference_t<decltype(a)>::value_type;
      static_assert(archive::flat<T>, "Mpi: per-particle arrays are sent as their bytes");
      per_particle += sizeof(T);
    });
    std::vector<MPI_Request> req;
    req.reserve(2 * peers_.size());
    for (auto& peer : peers_) {
      peer.in.resize(peer.recv_count * per_particle);
      req.emplace_back();
      detail::mpi_check(MPI_Irecv(peer.in.data(), int(peer.in.size()), MPI_BYTE, peer.rank, tag_,
                                  comm, &req.back()),
                        "MPI_Irecv");
    }
    for (auto& peer : peers_) {
      peer.out.resize(peer.send.size() * per_particle);
      unsigned char* o = peer.out.data();
      visit([&](auto& a) {
        using T = typename std::remove_reference_t<decltype(a)>::value_type;
        for (std::uint32_t i : peer.send) {
          std::memcpy(o, static_cast<const void*>(&a[i]), sizeof(T));
          o += sizeof(T);
        }
      });
      req.emplace_back();
      detail::mpi_check(MPI_Isend(peer.out.data(), int(peer.out.size()), MPI_BYTE, peer.rank, tag_,
                                  comm, &req.back()),
                        "MPI_Isend");
      bytes_sent_ += peer.out.size();
    }
    std::vector<MPI_Status> status(req.size());
    detail::mpi_check(MPI_Waitall(int(req.size()), req.data(), status.data()), "MPI_Waitall");
    for (std::size_t k = 0; k < peers_.size(); ++k) {
      int got = 0;
      MPI_Get_count(&status[k], MPI_BYTE, &got);
      if (std::size_t(got) != peers_[k].in.size())
        throw Error(fmt::format(
            "MPI halo: rank {} sent {} bytes, rank {} expected {} (the ranks' states differ in "
            "their arrays)",
            peers_[k].rank, got, rank(), peers_[k].in.size()));
    }
    for (auto& peer : peers_) {
      const unsigned char* in = peer.in.data();
      visit([&](auto& a) {
        using T = typename std::remove_reference_t<decltype(a)>::value_type;
        for (std::size_t k = 0; k < peer.recv_count; ++k) {
          std::memcpy(static_cast<void*>(&a[peer.recv_begin + k]), in, sizeof(T));
          in += sizeof(T);
        }
      });
    }
    ++exchanges_;
    exchange_seconds_ += MPI_Wtime() - t0;
  }

  static constexpr int tag_ = 0x5a17;
  std::vector<Peer> peers_;
  std::vector<std::pair<std::size_t, std::size_t>> scene_ranges_;
  std::vector<double> x0_;
  double travel_limit_ = 0;
  std::uint64_t bytes_sent_ = 0, exchanges_ = 0;
  mutable std::uint64_t reductions_ = 0;
  mutable double reduce_seconds_ = 0;
  double exchange_seconds_ = 0;
  bool decomposed_ = false;
};

}  // namespace shatter::solver
