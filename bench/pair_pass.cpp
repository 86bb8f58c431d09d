// SPDX-License-Identifier: MIT
// The two pair passes of a step alone (Google Benchmark) -- sph::velocity_gradient_pass
// (correction matrices and velocity gradients) and sph::force_pass (stress divergence and
// artificial viscosity) -- on a square (2D) or cubic (3D) lattice block, with fixed connectivity
// or with all neighbours in the kernel support, gradient correction on and off.
//
//   pair_pass [--dim=2,3] [--particles=1e4,1e5,1e6] [--threads=1,2] [--random-order] [--smoke]
//             [--benchmark_filter=REGEX] [--benchmark_repetitions=R] [--benchmark_format=json]
//             ...                                        (pair_pass --help: benchmark's flags)
//
// The lattice has spacing s = 0.1 mm and h = 1.2 s (Wendland C2, support 2h = 2.4 s). "fixed"
// keeps the pairs within (sqrt(Dim) + 0.05) s -- the driver's FixedConnectivity default, 8 or 26
// neighbours -- and "all" those within 2h (20 or 56 on the exact lattice). Particles are in
// lattice order, which is cell order (as the driver sorts them); --random-order adds the same
// blocks in a random permutation: the memory locality that the driver's re-sorting by cell
// restores. The pair list is built with neighbour::CellList outside the timed region, once per
// block. Benchmarks: <grad|force>/<dim>d/<fixed|all>/<cell|random>/corr_<on|off>/particles:N/
// threads:T; one iteration is one pass. "pairs" are CSR entries (each pair stored from both
// sides, as the gather loops visit them): counters pairs_per_s and s_per_pair (printed with SI
// prefixes, e.g. 10.2n = 10.2 ns per pair). Wall-clock time (the passes run on OpenMP threads).
// --smoke: 1,000 particles, both orders (a CI run, no timing meaning).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "microbench.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/kernel/wendland_c2.hpp"
#include "shatter/neighbour/cell_list.hpp"
#include "shatter/sph/correction.hpp"
#include "shatter/sph/pair_rates.hpp"
#include "shatter/sph/viscosity.hpp"

namespace {

using Kernel = shatter::kernel::WendlandC2;
constexpr double spacing = 1e-4;  // [m]
constexpr double h_ratio = 1.2;
constexpr double rho0 = 3215.0;  // SiC [kg/m^3]

/// A block of side round(N^(1/Dim)) lattice points with SiC-like state: a smooth velocity field
/// (so about half the pairs take the viscosity branch), a small density and stress variation (so
/// nothing is a compile-time or cache-friendly constant), the sound speed of SiC.
template <int Dim>
shatter::Particles<Dim> make_block(long n_target) {
  const long side = std::max(2L, std::lround(std::pow(double(n_target), 1.0 / Dim)));
  long n = 1;
  for (int d = 0; d < Dim; ++d) n *= side;
  const double L = side * spacing;
  shatter::Particles<Dim> ps;
  ps.resize(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    long rest = k;
    for (int d = 0; d < Dim; ++d) {
      ps.x[i][d] = (double(rest % side) + 0.5) * spacing;
      rest /= side;
    }
    const double phase = ps.x[i].sum() / L;
    ps.v[i] = bench::velocity_field<Dim, double>(ps.x[i], L);
    ps.m[i] = rho0 * std::pow(spacing, Dim);
    ps.rho[i] = rho0 * (1.0 + 1e-3 * std::sin(6.0 * phase));
    ps.h[i] = h_ratio * spacing;
    ps.c[i] = 11800.0;
    ps.p[i] = 1e8 * std::cos(5.0 * phase);
    shatter::Mat3<double> S = shatter::Mat3<double>::Zero();
    S.diagonal() << 2e7 * phase, -1e7 * phase, -1e7 * phase;
    S(0, 1) = S(1, 0) = 3e6;
    ps.S[i] = shatter::Particles<Dim>::Stress::from(S);
    ps.id[i] = static_cast<std::uint32_t>(k);
  }
  return ps;
}

/// Sorts the block by cell (the driver's layout) unless `keep_order`, and returns its pair list
/// within r spacings.
template <int Dim>
shatter::neighbour::PairList pairs_within(shatter::Particles<Dim>& ps, double r_spacings,
                                          bool keep_order) {
  const double r = r_spacings * spacing, r2 = r * r;
  shatter::neighbour::CellList<Dim> cells;
  cells.build(std::span<const shatter::Vec<Dim>>(ps.x), r);
  if (!keep_order) {
    ps.permute(cells.cell_order());
    cells.build(std::span<const shatter::Vec<Dim>>(ps.x), r);
  }
  shatter::neighbour::PairList pairs;
  cells.find(std::span<const shatter::Vec<Dim>>(ps.x), r, pairs,
             [&](std::uint32_t, std::uint32_t, double d2) { return d2 < r2; });
  return pairs;
}

/// One benchmark's block and pair list.
struct BlockKey {
  long n;
  bool all, random;
  bool operator==(const BlockKey&) const = default;
};

/// The block and pair list of the last key asked for: benchmark calls a benchmark several times
/// (to size its iteration count, and once per repetition), and the benchmarks of one block run
/// one after the other, so each block is built once.
template <int Dim>
std::pair<shatter::Particles<Dim>*, const shatter::neighbour::PairList*> block(BlockKey key) {
  static BlockKey cached{-1, false, false};
  static shatter::Particles<Dim> ps;
  static shatter::neighbour::PairList pairs;
  if (!(cached == key)) {
    ps = make_block<Dim>(key.n);
    if (key.random) {
      std::vector<std::uint32_t> perm(ps.size());
      std::iota(perm.begin(), perm.end(), 0u);
      std::shuffle(perm.begin(), perm.end(), std::mt19937(12345));
      ps.permute(perm);
    }
    // Fixed connectivity: the driver's FixedConnectivity radius; all: the kernel support 2h.
    const double r = key.all ? Kernel::support * h_ratio : std::sqrt(double(Dim)) + 0.05;
    pairs = pairs_within<Dim>(ps, r, key.random);
    cached = key;
  }
  return {&ps, &pairs};
}

template <class Corr, int Dim, bool Force>
void pair_pass(benchmark::State& state, BlockKey key, int threads) {
  auto [ps, pairs] = block<Dim>(key);
  const int before = shatter::thread_count();
  shatter::set_thread_count(threads);
  const Corr corr{};
  const shatter::sph::MonaghanViscosity visc{};
  std::vector<shatter::SymMat<Dim>> C;
  std::vector<shatter::Mat<Dim>> L, A;
  std::vector<double> de(ps->size());
  const shatter::sph::StoreHeating<double> heat{de.data()};
  // Untimed warm-up: allocates C, L and A, touches every page once, and gives the force pass
  // its correction matrices.
  shatter::sph::velocity_gradient_pass<Kernel>(*ps, *pairs, corr, C, L);
  shatter::sph::force_pass<Kernel>(*ps, *pairs, corr, C, visc, A, heat);
  for (auto _ : state) {
    if constexpr (Force)
      shatter::sph::force_pass<Kernel>(*ps, *pairs, corr, C, visc, A, heat);
    else
      shatter::sph::velocity_gradient_pass<Kernel>(*ps, *pairs, corr, C, L);
    benchmark::ClobberMemory();
  }
  const double entries = double(pairs->entries());
  state.counters["particles"] = double(ps->size());
  state.counters["threads"] = shatter::thread_count();
  state.counters["pairs"] = entries;
  state.counters["pairs_per_particle"] = entries / double(ps->size());
  state.counters["pairs_per_s"] =
      benchmark::Counter(entries, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["s_per_pair"] = benchmark::Counter(
      entries, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  shatter::set_thread_count(before);
}

template <int Dim>
void register_dim(const std::vector<long>& particles, const std::vector<long>& threads,
                  const std::vector<bool>& orders) {
  for (const long n : particles)
    for (const bool all : {false, true})
      for (const bool random : orders)
        for (const long t : threads)
          for (const bool corr : {true, false})
            for (const bool force : {false, true}) {
              const BlockKey key{n, all, random};
              const std::string name =
                  std::string(force ? "force/" : "grad/") + std::to_string(Dim) + "d/" +
                  (all ? "all/" : "fixed/") + (random ? "random/" : "cell/") +
                  (corr ? "corr_on" : "corr_off") + "/particles:" + std::to_string(n) +
                  "/threads:" + std::to_string(t);
              using On = shatter::sph::RandlesLibersky;
              using Off = shatter::sph::NoCorrection;
              const auto run = [key, t, corr, force](benchmark::State& st) {
                const int threads = int(t);
                if (corr && force) pair_pass<On, Dim, true>(st, key, threads);
                if (corr && !force) pair_pass<On, Dim, false>(st, key, threads);
                if (!corr && force) pair_pass<Off, Dim, true>(st, key, threads);
                if (!corr && !force) pair_pass<Off, Dim, false>(st, key, threads);
              };
              bench::with_min(benchmark::RegisterBenchmark(name.c_str(), run))
                  ->UseRealTime()
                  ->Unit(benchmark::kMillisecond);
            }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const bool smoke = bench::take_flag(argc, argv, "--smoke");
  const bool random = bench::take_flag(argc, argv, "--random-order") || smoke;
  bench::Sweep sweep;
  if (!bench::take_sweep(argc, argv, "pair_pass", smoke, 1'000, sweep)) return 2;
  const auto& [particles, threads, dims] = sweep;
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::vector<bool> orders =
      random ? std::vector<bool>{false, true} : std::vector<bool>{false};
  for (const long d : dims) {
    if (d == 2) register_dim<2>(particles, threads, orders);
    if (d == 3) register_dim<3>(particles, threads, orders);
  }
  benchmark::AddCustomContext(
      "block",
      "spacing 0.1 mm, h = 1.2 spacings, Wendland C2, Monaghan viscosity alpha = beta = 1");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
