// SPDX-License-Identifier: MIT
#pragma once
// Output observers: VTK snapshots and a progress line. (observe/ is the only library folder that
// may include io/.)
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/core/fields.hpp"
#include "shatter/core/types.hpp"
#include "shatter/io/vtk.hpp"
#include "shatter/observe/global.hpp"
#include "shatter/solver/state.hpp"

namespace shatter::observe {

/// \brief Writes DIR/PREFIX_NNNN.vtp every `interval` seconds of simulated time (and at the
/// start and end), and DIR/PREFIX.pvd at the end; binary appended by default, ASCII on request
/// (io::write_vtp). Ghosts of symmetry planes are not written. The point arrays, SI units:
///
/// | array | unit | what |
/// |---|---|---|
/// | every per-particle array of the state registry (solver::for_each_array) | the tag's | scalars
/// as they are, Dim-vectors padded to 3 components, integers (`id`, `body`, `initial_springs`) as
/// Int64: `velocity` [m/s], `acceleration` [m/s^2], `mass` [kg, per m in 2D, per m^2 in 1D, per rad
/// in r-z], `density` [kg/m^3], `smoothing_length` [m], `internal_energy` [J/kg], `pressure` [Pa,
/// compression positive], `sound_speed` [m/s], `plastic_work` and `viscous_heat` [J/kg], `id`
/// (creation id, stable across re-sorts), `body` (index in the scene) | | `stress` | Pa | Cauchy
/// stress sigma = S - p I, tension positive, symmetric: 6 components xx, yy, zz, xy, yz, xz (VTK's
/// order; all six also in 1D and 2D) | | `von_mises` | Pa | sqrt(3/2 S:S) | | `plastic_strain` | -
/// | the model's equivalent plastic strain (0 for models without) | | `damage` | - | the model's
/// damage in [0, 1] (0 for models without) | | `intact_springs` | - | the particle's summed spring
/// factors over its springs at t = 0 (1 without bonds) |
class VtkSnapshots {
 public:
  VtkSnapshots(std::string dir, std::string prefix, double interval,
               io::VtkFormat format = io::VtkFormat::binary)
      : dir_(std::move(dir)), prefix_(std::move(prefix)), interval_(interval), format_(format) {
    require_positive("VtkSnapshots", "interval", interval, "s");
  }
  /// \brief ... or at the first step at or after each of `times` [s] (and at the start and end).
  VtkSnapshots(std::string dir, std::string prefix, std::vector<double> times,
               io::VtkFormat format = io::VtkFormat::binary)
      : dir_(std::move(dir)),
        prefix_(std::move(prefix)),
        interval_(0),
        format_(format),
        times_(std::move(times)) {
    std::sort(times_.begin(), times_.end());
    next_ = times_.empty() ? std::numeric_limits<double>::infinity() : times_.front();
  }

  template <class Sim>
  void on_start(const Sim& sim) {
    good_ = write(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    if (double(sim.time()) >= next_ * (1 - 1e-12)) good_ = write(sim);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    if (last_ != double(sim.time())) write(sim);
    // One collection, from rank 0 (under MPI of every frame's .pvtp: every rank writes the same
    // frames, the schedule following the simulated time, which all share).
    if (rank_of(sim) == 0) series_.write(dir_ + "/" + prefix_ + ".pvd");
  }
  std::size_t written() const { return series_.size(); }
  /// The last frame written between steps (on the schedule or at the start), as its file name:
  /// every such state passed the health check. The frame on_end writes after a health failure
  /// is the failing state. Empty before the first frame.
  const std::string& last_good() const { return good_; }
  /// The schedule and the series so far (checkpoints; the files already written stay).
  template <class Ar>
  void serialize(Ar& ar) {
    ar(next_, last_, next_time_, series_, good_);
  }

 private:
  template <class Sim>
  std::string write(const Sim& sim) {
    const auto& ps = sim.particles();
    const std::size_t n = sim.owned();  // not the ghosts of symmetry planes
    constexpr int dim = Sim::dim;
    std::vector<double> xyz(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k) xyz[3 * i + k] = double(ps.x[i][k]);
    std::vector<io::PointField> fields;
    solver::for_each_array(sim.state(), [&](auto tag, const auto& a) {
      using Tag = decltype(tag);
      using T = std::decay_t<decltype(a[0])>;
      if constexpr (Tag::extent == field::Extent::particle &&
                    !std::is_same_v<Tag, field::Position> && !std::is_same_v<Tag, field::Damage> &&
                    !std::is_same_v<Tag, field::StressFactor>) {  // pass 2's scratch
        if (a.size() < n) return;  // not filled yet (before the first material update)
        if constexpr (std::is_integral_v<T>) {
          auto f = io::PointField::integral(Tag::label, 1);
          f.integers.reserve(n);
          for (std::size_t i = 0; i < n; ++i) f.integers.push_back(std::int64_t(a[i]));
          fields.push_back(std::move(f));
        } else if constexpr (std::is_arithmetic_v<T>) {
          io::PointField f(Tag::label, 1);
          f.values.reserve(n);
          for (std::size_t i = 0; i < n; ++i) f.values.push_back(double(a[i]));
          fields.push_back(std::move(f));
        } else if constexpr (std::is_same_v<T, Vec<dim, typename Sim::Real>>) {
          io::PointField f(Tag::label, 3, std::vector<double>(3 * n, 0.0));
          for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < dim; ++k) f.values[3 * i + k] = double(a[i][k]);
          fields.push_back(std::move(f));
        }
      }
    });
    io::PointField sigma("stress", 6), vm("von_mises", 1), eps("plastic_strain", 1),
        dmg("damage", 1), springs("intact_springs", 1);
    sigma.component_names = {"xx", "yy", "zz", "xy", "yz", "xz"};
    sigma.values.reserve(6 * n);
    const auto d = sim.damage_field();
    const auto f = sim.intact_fraction();
    for (std::size_t i = 0; i < n; ++i) {
      const Mat3<double> s =
          ps.S[i].matrix().template cast<double>() - double(ps.p[i]) * Mat3<double>::Identity();
      for (double c : {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(1, 2), s(0, 2)})
        sigma.values.push_back(c);
      vm.values.push_back(double(von_mises(ps.S[i].matrix())));
      dmg.values.push_back(double(d[i]));
      springs.values.push_back(double(f[i]));
    }
    eps.values.assign(n, 0.0);
    solver::for_each_group(sim.groups(), [&](const auto& g) {
      if constexpr (requires { g.model.plastic_strain(g.state[0]); })
        for (std::size_t i = g.begin; i < g.end && i < n; ++i)
          eps.values[i] = double(g.model.plastic_strain(g.state[i - g.begin]));
    });
    for (auto* extra : {&sigma, &vm, &eps, &dmg, &springs}) fields.push_back(std::move(*extra));
    // Under MPI each rank writes its own particles as one piece of the frame, and rank 0 the
    // frame's .pvtp, which lists them.
    const std::string frame = fmt::format("{}_{:04d}", prefix_, series_.size());
    std::string name = frame + ".vtp";
    if (const int ranks = ranks_of(sim); ranks > 1) {
      io::write_vtp(dir_ + "/" + fmt::format("{}_r{}.vtp", frame, rank_of(sim)), xyz, fields,
                    format_);
      std::vector<std::string> pieces;
      for (int q = 0; q < ranks; ++q) pieces.push_back(fmt::format("{}_r{}.vtp", frame, q));
      name = frame + ".pvtp";
      if (rank_of(sim) == 0) io::write_pvtp(dir_ + "/" + name, fields, pieces);
    } else {
      io::write_vtp(dir_ + "/" + name, xyz, fields, format_);
    }
    series_.add(double(sim.time()), name);
    last_ = double(sim.time());
    if (times_.empty()) {
      while (next_ <= last_ * (1 + 1e-12)) next_ += interval_;
    } else {
      while (next_time_ < times_.size() && times_[next_time_] <= last_ * (1 + 1e-12)) ++next_time_;
      next_ =
          next_time_ < times_.size() ? times_[next_time_] : std::numeric_limits<double>::infinity();
    }
    return name;
  }

  std::string dir_, prefix_;
  double interval_;
  io::VtkFormat format_;
  double next_ = 0, last_ = -1;
  std::vector<double> times_;
  std::size_t next_time_ = 0;
  io::PvdSeries series_;
  std::string good_;
};

/// \brief Prints a progress line to stderr about once per `period_s` of wall time:
/// percentage, step, simulated time, time step and the estimated time left.
class Progress {
 public:
  explicit Progress(double t_end, double period_s = 1.0) : t_end_(t_end), period_(period_s) {}

  template <class Sim>
  void on_start(const Sim&) {
    start_ = last_ = Clock::now();
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < period_) return;
    last_ = now;
    print(sim, now);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    print(sim, Clock::now());
  }

 private:
  using Clock = std::chrono::steady_clock;
  template <class Sim>
  void print(const Sim& sim, Clock::time_point now) const {
    if (rank_of(sim) != 0) return;  // one line per run, from rank 0
    const double frac = t_end_ > 0 ? double(sim.time()) / t_end_ : 1.0;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double eta = frac > 0 ? el * (1 - frac) / frac : 0.0;
    fmt::print(stderr,
               "[{:5.1f}%] step {:7d}  t = {:.4e} s  dt = {:.3e} s  elapsed {:.1f} s  "
               "left ~{:.1f} s\n",
               100 * frac, sim.step_count(), double(sim.time()), double(sim.dt()), el, eta);
  }
  double t_end_, period_;
  Clock::time_point start_{}, last_{};
};

}  // namespace shatter::observe
