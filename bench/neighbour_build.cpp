// SPDX-License-Identifier: MIT
// Cell-list build and build + find (Google Benchmark) on a jittered lattice (2D square, 3D
// cubic), at 1e4, 1e5 and 1e6 particles and 1 and 2 OpenMP threads.
//
//   neighbour_build [--dim=2,3] [--particles=1e4,1e5,1e6] [--threads=1,2] [--smoke]
//                   [--benchmark_filter=REGEX] [--benchmark_repetitions=R]
//                   [--benchmark_format=json] ...  (neighbour_build --help: benchmark's flags)
//
// Lattice spacing 1 [m], each point moved by up to 0.2 spacing per axis (seeded, so every run
// sees the same cloud); search radius 2.4 spacings (a kernel of support 2h with h = 1.2
// spacings). Benchmarks: build/<dim>d/particles:N/threads:T (binning and counting sort alone)
// and build_find/... (one build and one find, as the driver does per rebuild; find's time is the
// difference). "pairs" counts CSR entries, each pair stored from both sides as the solver's
// gather loops use them; pairs_per_s is entries / (build + find) time. Wall-clock time (the find
// runs on OpenMP threads). --smoke: 2,000 particles (a CI run, no timing meaning).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "microbench.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/types.hpp"
#include "shatter/neighbour/cell_list.hpp"
#include "shatter/neighbour/pair_list.hpp"

namespace {

constexpr double radius = 2.4;  // search radius [lattice spacings]

/// Lattice of side round(N^(1/Dim)) with spacing 1 [m], each point moved by up to 0.2 spacing
/// per axis (seeded, so every run sees the same cloud).
template <int Dim>
std::vector<shatter::Vec<Dim>> jittered_lattice(long n) {
  const long side = std::max(1L, std::lround(std::pow(double(n), 1.0 / Dim)));
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  std::vector<shatter::Vec<Dim>> x;
  long total = 1;
  for (int d = 0; d < Dim; ++d) total *= side;
  x.reserve(static_cast<std::size_t>(total));
  for (long k = 0; k < total; ++k) {
    shatter::Vec<Dim> p;
    long rest = k;
    for (int d = 0; d < Dim; ++d) {
      p[d] = double(rest % side) + jitter(gen);
      rest /= side;
    }
    x.push_back(p);
  }
  return x;
}

/// The lattice of the last (Dim, n) asked for: benchmark calls a benchmark several times (to
/// size its iteration count, and once per repetition), and the benchmarks of one lattice run
/// one after the other, so it is built once.
template <int Dim>
const std::vector<shatter::Vec<Dim>>& lattice(long n) {
  static long cached_n = -1;
  static std::vector<shatter::Vec<Dim>> x;
  if (cached_n != n) {
    x = jittered_lattice<Dim>(n);
    cached_n = n;
  }
  return x;
}

template <int Dim, bool Find>
void neighbour_build(benchmark::State& state, long n, int threads) {
  const auto& x = lattice<Dim>(n);
  const std::span<const shatter::Vec<Dim>> xs(x);
  const auto all = [](std::uint32_t, std::uint32_t, double) { return true; };
  const int before = shatter::thread_count();
  shatter::set_thread_count(threads);
  shatter::neighbour::CellList<Dim> cells;
  shatter::neighbour::PairList out;
  for (auto _ : state) {
    cells.build(xs, radius);
    if constexpr (Find) cells.find(xs, radius, out, all);
    benchmark::ClobberMemory();
  }
  state.counters["particles"] = double(x.size());
  state.counters["threads"] = shatter::thread_count();
  if constexpr (Find) {
    const double pairs = double(out.entries());
    state.counters["pairs"] = pairs;
    state.counters["pairs_per_particle"] = pairs / double(x.size());
    state.counters["pairs_per_s"] =
        benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  }
  shatter::set_thread_count(before);
}

template <int Dim>
void register_dim(const std::vector<long>& particles, const std::vector<long>& threads) {
  for (const long n : particles)
    for (const int t : threads)
      for (const bool find : {false, true}) {
        const std::string name = std::string(find ? "build_find/" : "build/") +
                                 std::to_string(Dim) + "d/particles:" + std::to_string(n) +
                                 "/threads:" + std::to_string(t);
        const auto run = [n, t, find](benchmark::State& st) {
          if (find)
            neighbour_build<Dim, true>(st, n, t);
          else
            neighbour_build<Dim, false>(st, n, t);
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
  bench::Sweep sweep;
  if (!bench::take_sweep(argc, argv, "neighbour_build", smoke, 2'000, sweep)) return 2;
  const auto& [particles, threads, dims] = sweep;
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (const long d : dims) {
    if (d == 2) register_dim<2>(particles, threads);
    if (d == 3) register_dim<3>(particles, threads);
  }
  benchmark::AddCustomContext("lattice", "spacing 1, jitter +-0.2, radius 2.4 spacings");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
