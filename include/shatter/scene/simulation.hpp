// SPDX-License-Identifier: MIT
#pragma once
// The driver: composes the scheme's policies into a time step and owns the time loop.
//
// One step (kick-drift-kick leapfrog):
//   1. kick v += dt/2 a, drift x += dt v
//   2. neighbours: ordinary SPH rebuilds its list (re-sorting by cell every few steps);
//      fixed connectivity keeps the list of t = 0; contact candidates are searched if enabled
//   3. per body, on its concrete model, one fused loop over its particles: pair pass 1
//      (correction matrix, velocity gradient), then at once the material update (continuity,
//      Jaumann deviatoric update, strength model, EOS pressure, sound speed, energy) and the
//      particle's stress factor sigma C / rho^2 for pass 2; the velocity gradient never goes
//      to memory
//   4. pseudo-springs from the new damage
//   5. pair pass 2: accelerations from the new stress, artificial viscosity (its heating goes
//      straight into the energy); contact forces
//   6. kick v += dt/2 a; new CFL step; health check; observers
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "shatter/bond/pseudo_spring.hpp"
#include "shatter/core/error.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/material/point.hpp"
#include "shatter/material/update_range.hpp"
#include "shatter/neighbour/pair_list.hpp"
#include "shatter/scene/body.hpp"
#include "shatter/scene/health.hpp"
#include "shatter/scene/material_groups.hpp"
#include "shatter/scene/observer.hpp"
#include "shatter/scene/scheme.hpp"
#include "shatter/sph/pair_rates.hpp"

namespace shatter {

/// \brief What the driver knows of a body after it is added.
template <class Real>
struct BodyInfo {
  std::string name;
  Real spacing = 0, h_ratio = 0;
  std::size_t begin = 0, end = 0;  ///< particle range
};

/// \brief The simulation driver for a scheme S (see SchemeDefaults).
///
/// Usage: set policy parameters (viscosity, contact, integrator, ...), add bodies with their
/// materials, call initialise() (or let run() do it), then run(t_end, observers...).
template <Scheme S>
class Simulation {
 public:
  static constexpr int dim = S::dim;
  using Real = typename S::Real;
  using Kernel = typename S::Kernel;
  using Materials = typename S::Materials;
  using ParticleSet = Particles<dim, Real>;
  using VecD = Vec<dim, Real>;

  // Policy instances: runtime parameters of each policy. Empty "off" policies take no space.
  [[no_unique_address]] typename S::Interaction interaction{};
  [[no_unique_address]] typename S::Correction correction{};
  [[no_unique_address]] typename S::Viscosity viscosity{};
  [[no_unique_address]] typename S::Contact contact{};
  [[no_unique_address]] typename S::Bonds bonds{};
  [[no_unique_address]] typename S::Integrator integrator{};
  HealthLimits health{};

  /// \brief Adds a body filled with a square/cubic lattice, made of `model`. Returns its index.
  template <material::StrengthModel M>
  std::size_t add_body(const scene::Body<dim, Real>& body, const M& model) {
    static_assert(Materials::template contains<M>,
                  "add_body: this material type is not in the scheme's material::Set");
    require(!initialised_, body.name, "add_body after initialise", 1, "(not allowed)");
    require_positive(body.name, "spacing", body.spacing, "m");
    require_positive(body.name, "h_ratio (smoothing length / spacing)", body.h_ratio);
    const auto pts = body.shape ? scene::lattice(*body.shape, body.spacing, body.name)
                                : scene::lattice(body.box, body.spacing, body.name);
    const std::size_t b = bodies_.size();
    require(b < 65535, body.name, "number of bodies", double(b + 1), "[1, 65535]");
    const std::size_t n0 = ps_.size();
    ps_.resize(n0 + pts.size());
    const Real rho0 = model.reference_density();
    const Real mass = rho0 * std::pow(body.spacing, Real(dim));
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::size_t i = n0 + k;
      ps_.x[i] = pts[k];
      ps_.v[i] = body.velocity;
      ps_.m[i] = mass;
      ps_.rho[i] = rho0;
      ps_.h[i] = body.h_ratio * body.spacing;
      ps_.body[i] = static_cast<std::uint16_t>(b);
      ps_.id[i] = static_cast<std::uint32_t>(i);
    }
    bodies_.push_back({body.name, body.spacing, body.h_ratio, n0, ps_.size()});
    spacing_.push_back(body.spacing);
    auto& vec = std::get<std::vector<scene::Group<M>>>(groups_);
    vec.push_back({model, n0, ps_.size(), {}});
    vec.back().state.resize(pts.size());
    return b;
  }

  /// \brief Bonds bodies a and b with tension-only interface springs that break when the
  /// tensile normal stress across them reaches `strength` [Pa] (the weaker material's tensile
  /// strength; see bond::Interface). Needs a scheme with pseudo-springs.
  void bond_bodies(std::size_t a, std::size_t b, Real strength) {
    static_assert(S::Bonds::enabled, "bond_bodies needs a scheme with pseudo-spring bonds");
    static_assert(S::Interaction::fixed, "bond_bodies needs fixed connectivity");
    require(!initialised_, "bond_bodies", "call after initialise", 1, "(not allowed)");
    require(a < bodies_.size() && b < bodies_.size() && a != b, "bond_bodies", "body index",
            double(std::max(a, b)), "two different bodies already added");
    require_positive("bond_bodies", "interface strength", double(strength), "Pa");
    interfaces_.push_back({std::uint16_t(a), std::uint16_t(b), double(strength)});
  }

  /// \brief Sorts particles by cell inside each body, builds the interaction list, evaluates
  /// the materials and the first accelerations and time step.
  void initialise() {
    if (initialised_) return;
    require(!bodies_.empty(), "Simulation", "number of bodies", 0, "[1, inf)");
    check_support();
    resort();
    if constexpr (S::Interaction::fixed) build_fixed_connectivity();
    rebuild_lists(Real(0));
    material_update(Real(0));
    forces(Real(0));
    dt_ = next_dt();
    dt_initial_ = dt_;
    initialised_ = true;
  }

  /// \brief Advances one step of at most max_dt [s].
  void step(Real max_dt = std::numeric_limits<Real>::infinity()) {
    if (!initialised_) initialise();
    const Real dt = std::min(dt_, max_dt);
    integrator.kick(ps_, Real(0.5) * dt);
    integrator.drift(ps_, dt);
    if constexpr (!S::Interaction::fixed) {
      if (++since_resort_ >= std::max(1, interaction.resort_interval)) {
        resort();
        since_resort_ = 0;
      }
    }
    rebuild_lists(dt);
    material_update(dt);
    if constexpr (S::Bonds::enabled) update_bonds();
    forces(dt);
    integrator.kick(ps_, Real(0.5) * dt);
    t_ += dt;
    ++steps_;
    dt_ = next_dt();
    health_check(ps_, health, steps_, t_, dt_, dt_initial_);
  }

  /// \brief Runs to t_end [s], calling observers after every step. If the health check stops
  /// the run, observers' on_end still runs (the failing state is written), then it rethrows.
  template <class... Obs>
  void run(Real t_end, Obs&... obs) {
    if (!initialised_) initialise();
    require(t_end >= t_, "Simulation::run", "end time", t_end, "[current time, inf)", "s");
    (scene::notify_start(obs, *this), ...);
    try {
      while (t_ < t_end * (Real(1) - Real(1e-12))) {
        step(t_end - t_);
        (obs.on_step(*this), ...);
      }
    } catch (const HealthError&) {
      (scene::notify_end(obs, *this), ...);
      throw;
    }
    (scene::notify_end(obs, *this), ...);
  }

  // Read access for observers, probes and tests. Velocities and stresses may be set between
  // steps; positions only before initialise() (the contact candidates track displacement from
  // the velocities the steps drift with).
  const ParticleSet& particles() const { return ps_; }
  ParticleSet& particles() { return ps_; }
  const std::vector<BodyInfo<Real>>& bodies() const { return bodies_; }
  std::span<const Real> body_spacing() const { return spacing_; }
  const neighbour::PairList& pairs() const { return pairs_; }
  const neighbour::PairList& contact_pairs() const { return contact_pairs_; }
  /// Correction matrices C_i (symmetric; empty without correction).
  const std::vector<SymMat<dim, Real>>& correction_matrices() const { return C_; }
  std::size_t correction_fallbacks() const { return fallbacks_; }
  /// How many times the contact candidates were searched (0 without contact).
  std::size_t contact_searches() const { return contact_builds_; }
  Real time() const { return t_; }
  Real dt() const { return dt_; }
  std::size_t step_count() const { return steps_; }
  bool initialised() const { return initialised_; }
  /// Incremented whenever particles are re-sorted (indices change; creation ids do not).
  std::size_t layout_version() const { return layout_version_; }
  /// Cumulative plastic work per particle [J/kg].
  const std::vector<Real>& plastic_work() const { return wp_; }
  auto& groups() { return groups_; }
  const auto& groups() const { return groups_; }

  /// \brief Breaks every spring (i, j) with pred(x_i, x_j) true (a pre-crack or notch, or a cut
  /// in a test); broken springs never heal. Initialises first. Returns the springs broken.
  template <class Pred>
  std::size_t break_springs(Pred&& pred) {
    static_assert(S::Bonds::enabled, "break_springs needs a scheme with pseudo-spring bonds");
    initialise();
    std::size_t n = 0;
    for (std::size_t i = 0; i < ps_.size(); ++i)
      for (std::uint32_t k = pairs_.begin(i); k < pairs_.end(i); ++k)
        if (springs_.f[k] > 0 && pred(ps_.x[i], ps_.x[pairs_.index[k]])) {
          springs_.f[k] = 0;
          ++n;
        }
    for (std::size_t q = 0; q < springs_.iface_entry.size(); ++q)
      if (springs_.f[springs_.iface_entry[q]] == 0) springs_.iface_broken[q] = 1;
    if (n > 0) springs_broke_ = true;
    forces(Real(0));  // the accelerations of the next half kick see the cut
    return n / 2;
  }

  /// Heap bytes of the driver's per-particle and per-pair arrays beyond the particle set and
  /// the lists it exposes: spring state, damage copy, stress-factor scratch (not the cell list).
  std::size_t internal_bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t n = b(damage_) + b(row_of_entry_) + b(A_);
    if constexpr (S::Bonds::enabled)
      n += b(springs_.f) + b(springs_.initial_count) + b(springs_.iface_entry) +
           b(springs_.iface_r0) + b(springs_.iface_strength) + b(springs_.iface_broken);
    return n;
  }

  /// Spring state (interaction factor per pair-list entry); schemes with bonds only.
  const auto& springs() const {
    static_assert(S::Bonds::enabled, "springs(): this scheme has no pseudo-spring bonds");
    return springs_;
  }
  /// Broken springs, each counted once (0 without bonds).
  std::size_t broken_springs() const {
    if constexpr (S::Bonds::enabled)
      return springs_.broken();
    else
      return 0;
  }
  /// Per particle: sum of its springs' factors over their number at t = 0 (1 = all intact);
  /// 1 everywhere without bonds.
  std::vector<Real> intact_fraction() const {
    std::vector<Real> out(ps_.size(), Real(1));
    if constexpr (S::Bonds::enabled) {
      for (std::size_t i = 0; i < ps_.size(); ++i) {
        Real sum = 0;
        for (std::uint32_t k = pairs_.begin(i); k < pairs_.end(i); ++k)
          sum += Real(sph::PairFactor::value(springs_.f[k]));
        const auto n0 = springs_.initial_count[i];
        out[i] = n0 ? sum / Real(n0) : Real(0);
      }
    }
    return out;
  }

  /// Damage of every particle in [0, 1] (0 for models without damage).
  std::vector<Real> damage_field() const {
    std::vector<Real> d(ps_.size(), Real(0));
    scene::for_each_group(groups_, [&](const auto& g) {
      using M = std::decay_t<decltype(g.model)>;
      if constexpr (M::has_damage)
        for (std::size_t i = g.begin; i < g.end; ++i) d[i] = g.model.damage(g.state[i - g.begin]);
    });
    return d;
  }

  /// Elastic energy in contact springs [J] (0 without contact).
  Real contact_energy() const {
    if constexpr (S::Contact::enabled) {
      return contact.energy(ps_, contact_pairs_, std::span<const Real>(spacing_));
    } else {
      return Real(0);
    }
  }

 private:
  using GroupsT = typename scene::GroupTuple<Materials>::type;

  void check_support() const {
    for (const auto& b : bodies_) {
      const Real support = Real(Kernel::support) * b.h_ratio;
      if constexpr (S::Interaction::fixed) {
        const Real rf = Real(interaction.radius(dim, 1.0));
        require(support > rf, b.name,
                "kernel support / spacing (support * h_ratio) for fixed connectivity",
                double(support),
                fmt::format("({:g}, inf): the kernel must reach the immediate neighbours", rf));
      } else {
        require(support > Real(1), b.name, "kernel support / spacing", double(support), "(1, inf)");
      }
    }
  }

  /// Sort particles by cell inside each body (a body stays one contiguous range).
  void resort() {
    const std::size_t n = ps_.size();
    typename S::NeighbourSearch search;
    search.build(std::span<const VecD>(ps_.x), max_search_radius());
    const auto& order = search.cell_order();
    std::vector<std::uint32_t> perm;
    perm.reserve(n);
    std::vector<std::vector<std::uint32_t>> per_body(bodies_.size());
    for (auto i : order) per_body[ps_.body[i]].push_back(i);
    for (auto& v : per_body) perm.insert(perm.end(), v.begin(), v.end());
    ps_.permute(perm);
    ++layout_version_;
    contact_stale_ = true;  // the candidate list holds old indices
    if (!wp_.empty()) ParticleSet::apply(perm, wp_);
    scene::for_each_group(groups_, [&](auto& g) {
      std::vector<std::uint32_t> local(g.end - g.begin);
      for (std::size_t k = g.begin; k < g.end; ++k)
        local[k - g.begin] = perm[k] - static_cast<std::uint32_t>(g.begin);
      g.state.permute(local);
    });
  }

  Real max_search_radius() const {
    Real r = 0;
    for (const auto& b : bodies_) {
      Real rb = Real(Kernel::support) * b.h_ratio * b.spacing;
      if constexpr (S::Interaction::fixed) rb = Real(interaction.radius(dim, b.spacing));
      r = std::max({r, rb, b.spacing});
    }
    return r;
  }

  bool bonded(std::uint16_t a, std::uint16_t b) const {
    for (const auto& f : interfaces_)
      if ((f.body_a == a && f.body_b == b) || (f.body_a == b && f.body_b == a)) return true;
    return false;
  }

  void build_fixed_connectivity() {
    typename S::NeighbourSearch search;
    const std::span<const VecD> x(ps_.x);
    const Real r = max_search_radius();
    search.build(x, r);
    std::vector<Real> rb2;
    for (const auto& b : bodies_) {
      const Real rr = Real(interaction.radius(dim, b.spacing));
      rb2.push_back(rr * rr);
    }
    search.find(x, r, pairs_, [&](std::uint32_t i, std::uint32_t j, Real d2) {
      const auto bi = ps_.body[i], bj = ps_.body[j];
      if (bi == bj) return d2 < rb2[bi];
      return bonded(bi, bj) && d2 < std::min(rb2[bi], rb2[bj]);
    });
    if constexpr (S::Bonds::enabled) {
      springs_.f.assign(pairs_.entries(), sph::PairFactor::one);
      springs_.initial_count.resize(ps_.size());
      if (!interfaces_.empty()) row_of_entry_.resize(pairs_.entries());
      for (std::size_t i = 0; i < ps_.size(); ++i) {
        springs_.initial_count[i] =
            std::uint8_t(std::min<std::uint32_t>(255, pairs_.end(i) - pairs_.begin(i)));
        for (std::uint32_t k = pairs_.begin(i); k < pairs_.end(i); ++k) {
          const std::uint32_t j = pairs_.index[k];
          if (interfaces_.empty()) continue;
          row_of_entry_[k] = std::uint32_t(i);
          if (ps_.body[i] == ps_.body[j]) continue;
          double strength = 0;
          for (const auto& f : interfaces_)
            if ((f.body_a == ps_.body[i] && f.body_b == ps_.body[j]) ||
                (f.body_a == ps_.body[j] && f.body_b == ps_.body[i]))
              strength = f.strength;
          springs_.iface_entry.push_back(k);
          springs_.iface_r0.push_back(float((ps_.x[i] - ps_.x[j]).norm()));
          springs_.iface_strength.push_back(float(strength));
          springs_.iface_broken.push_back(0);
        }
      }
      damage_.assign(ps_.size(), 0.0f);
    }
  }

  /// True if i and j share a spring that still carries interaction (binary search in row i).
  bool connected(std::uint32_t i, std::uint32_t j) const {
    const auto* b = pairs_.index.data() + pairs_.begin(i);
    const auto* e = pairs_.index.data() + pairs_.end(i);
    const auto* it = std::lower_bound(b, e, j);
    if (it == e || *it != j) return false;
    if constexpr (S::Bonds::enabled)
      return springs_.f[std::size_t(it - pairs_.index.data())] > 0;
    else
      return true;
  }

  void update_bonds() {
    if (bond::update_springs(bonds.rule, pairs_, damage_, springs_) > 0) springs_broke_ = true;
    if (!springs_.iface_entry.empty())
      bond::update_interfaces(ps_, pairs_, row_of_entry_, damage_, springs_);
  }

  auto weights() const {
    if constexpr (S::Bonds::enabled)
      return sph::EntryWeights{springs_.f.data()};
    else
      return sph::UnitWeights{};
  }

  void rebuild_lists(Real dt) {
    constexpr bool rebuild_pairs = !S::Interaction::fixed;
    const std::span<const VecD> x(ps_.x);
    bool built = false;
    if constexpr (rebuild_pairs) {
      search_.build(x, max_search_radius());
      built = true;
      const Real sup = Real(Kernel::support);
      search_.find(x, max_search_radius(), pairs_, [&](std::uint32_t i, std::uint32_t j, Real d2) {
        const Real rr = sup * Real(0.5) * (ps_.h[i] + ps_.h[j]);
        return ps_.body[i] == ps_.body[j] && d2 < rr * rr;
      });
    }
    if constexpr (S::Contact::enabled) rebuild_contact_candidates(built, dt);
  }

  /// Contact candidates: a Verlet list of pairs within (1 + skin) spacings, rebuilt only when
  /// some particle may have moved skin/2 spacings since the last build (then no pair can have
  /// come within one spacing unseen), when springs broke (new fragment pairs) or particles were
  /// re-sorted. The penalty force acts only below one spacing, so the result is the same as a
  /// search every step; in a solid a particle moves ~1% of a spacing per step, so the search
  /// runs every few tens of steps instead of every step. The displacement since the last build
  /// is bounded by the sum over steps of dt max_i |v_i| (the drift moves x by dt v), which needs
  /// no copy of the positions.
  void rebuild_contact_candidates(bool cells_built, Real dt) {
    if (bodies_.size() < 2 && !S::Bonds::enabled) {
      // One body whose pairs all interact: nothing can come into contact, so no search.
      if (contact_pairs_.offset.size() != ps_.size() + 1)
        contact_pairs_.offset.assign(ps_.size() + 1, 0);
      return;
    }
    const std::span<const VecD> x(ps_.x);
    Real smax = 0;
    for (const auto& b : bodies_) smax = std::max(smax, b.spacing);
    const Real skin = Real(contact.skin) * smax, rc = smax + skin;
    bool need = contact_stale_ || springs_broke_;
    if (!need) {
      const Real v2 = parallel_min<Real>(0, ps_.size(), Real(0),
                                         [&](std::size_t i) { return -ps_.v[i].squaredNorm(); });
      travel_ += dt * std::sqrt(-v2);
      need = Real(2) * travel_ >= skin;
    }
    if (!need) return;
    if (!cells_built || rc > max_search_radius())
      search_.build(x, std::max(rc, max_search_radius()));
    search_.find(x, rc, contact_pairs_, [&](std::uint32_t i, std::uint32_t j, Real) {
      if (ps_.body[i] != ps_.body[j]) return true;
      // Within a body, particles whose spring has broken (fragments) meet through contact.
      if constexpr (S::Bonds::enabled)
        return !connected(i, j);
      else
        return false;
    });
    travel_ = 0;
    contact_stale_ = false;
    springs_broke_ = false;
    ++contact_builds_;
  }

  /// Step 3: per body on its concrete model, pass 1 at each particle, its material update and
  /// its stress factor for pass 2, in one loop (see the top of this file). Pass 1 at i reads
  /// only x, v, m, h of the neighbours and rho_i, none of which another particle's update
  /// writes, so the fused loop gives what the separate passes give.
  void material_update(Real dt) {
    const std::size_t n = ps_.size();
    if constexpr (S::Correction::enabled) C_.resize(n);
    A_.resize(n);
    if (wp_.size() != n) wp_.assign(n, Real(0));
    const auto w = weights();
    std::size_t fallbacks = 0;
    scene::for_each_group(groups_, [&](auto& g) {
      fallbacks += parallel_count<std::size_t>(g.begin, g.end, [&](std::size_t i) {
        Mat<dim, Real> L;
        SymMat<dim, Real> Ci;
        const bool ok = sph::velocity_gradient_at<Kernel>(ps_, pairs_, correction, w, i, L, Ci);
        update_point(g, i, dt, L);
        if constexpr (S::Correction::enabled) C_[i] = Ci;
        A_[i] = sph::stress_factor<typename S::Correction>(ps_, i, Ci);
        return ok ? 0 : 1;
      });
    });
    fallbacks_ = fallbacks;
  }

  template <class G>
  void update_point(G& g, std::size_t i, Real dt, const Mat<dim, Real>& L) {
    material::Point<Real> pt;
    pt.rho = ps_.rho[i];
    pt.e = ps_.e[i];
    pt.S = ps_.S[i].matrix();
    pt.p = ps_.p[i];
    material::step_point(g.model, embed3<dim>(L), dt, pt, g.state[i - g.begin]);
    ps_.rho[i] = pt.rho;
    ps_.e[i] = pt.e;
    ps_.S[i] = ParticleSet::Stress::from(pt.S);
    ps_.p[i] = pt.p;
    ps_.c[i] = pt.c;
    wp_[i] += pt.plastic_work / pt.rho;
    if constexpr (S::Bonds::enabled) damage_[i] = float(g.model.damage(g.state[i - g.begin]));
  }

  /// Step 5, from the stress factors of the last material update; the viscous heating of the
  /// step, dt_heat de, goes into the energy (dt_heat = 0 when only the forces are wanted).
  void forces(Real dt_heat) {
    sph::force_pair_pass<Kernel, typename S::Correction>(
        ps_, pairs_, C_, viscosity, A_, sph::AddHeating<Real>{ps_.e.data(), dt_heat}, weights());
    if constexpr (S::Contact::enabled) {
      contact_time_ =
          contact_pairs_.entries() == 0
              ? std::numeric_limits<Real>::infinity()
              : contact.add_forces(ps_, contact_pairs_, std::span<const Real>(spacing_));
    }
  }

  Real next_dt() const {
    Real dt = integrator.stable_dt(ps_);
    // Penalty springs: leapfrog is stable for dt < 2 sqrt(m/k); keep a factor cfl on that.
    if constexpr (S::Contact::enabled)
      dt = std::min(dt, Real(2) * Real(integrator.cfl) * contact_time_);
    return dt;
  }

  ParticleSet ps_;
  GroupsT groups_;
  std::vector<BodyInfo<Real>> bodies_;
  std::vector<Real> spacing_;
  neighbour::PairList pairs_, contact_pairs_;
  typename S::NeighbourSearch search_;
  std::vector<SymMat<dim, Real>> C_;
  std::vector<Mat<dim, Real>> A_;  // stress factors sigma C / rho^2 (pass 2)
  std::vector<Real> wp_;
  struct NoSprings {};
  // Spring arrays exist only in schemes with bonds: an empty member otherwise.
  using SpringStorage = std::conditional_t<S::Bonds::enabled, bond::SpringState<Real>, NoSprings>;
  [[no_unique_address]] SpringStorage springs_;
  std::vector<float> damage_;  // per particle, filled only with bonds (float: it feeds f_ij)
  std::vector<std::uint32_t> row_of_entry_;  // pair-list entry -> row, only with bonds
  std::vector<bond::Interface> interfaces_;
  Real travel_ = 0;  // bound on any particle's displacement since the last contact search [m]
  std::size_t contact_builds_ = 0;
  bool contact_stale_ = true;   // no search yet, or particles re-sorted since
  bool springs_broke_ = false;  // since the last contact-candidate search

 public:
  /// True when the scheme stores no spring arrays (compile-time; for the zero-cost check).
  static constexpr bool stores_springs = !std::is_empty_v<SpringStorage>;

 private:
  std::size_t fallbacks_ = 0;
  Real contact_time_ = std::numeric_limits<Real>::infinity();
  Real t_ = 0, dt_ = 0, dt_initial_ = 0;
  std::size_t steps_ = 0, layout_version_ = 0;
  int since_resort_ = 0;
  bool initialised_ = false;
};

}  // namespace shatter
