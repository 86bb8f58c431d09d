// SPDX-License-Identifier: MIT
// Kernel evaluations per second (Google Benchmark): W and dW of each kernel in 1, 2 and 3
// dimensions, over 4e6 radii spread across [0, 1.1 support h) (so ~9% fall outside the support
// and take the early return, as in a real neighbour list built with a slightly larger radius).
// Single thread. One iteration is one pass over all radii.
//
//   kernel_eval [--smoke] [--benchmark_filter=REGEX] [--benchmark_repetitions=R]
//               [--benchmark_format=json] ...      (kernel_eval --help: benchmark's flags)
//
// Benchmarks are named W/<kernel>/<dim>d and dW/<kernel>/<dim>d; counters: evals_per_s and
// s_per_eval (printed with SI prefixes, e.g. 2.9n = 2.9 ns). The radii are read from memory and
// each pass's sum goes through benchmark::DoNotOptimize, so the compiler can neither hoist the
// evaluation out of the loop nor drop it. --smoke: 20,000 radii (a CI run, no timing meaning).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "microbench.hpp"
#include "shatter/kernel/cubic_spline.hpp"
#include "shatter/kernel/wendland_c2.hpp"
#include "shatter/kernel/wendland_c4.hpp"

namespace {

/// The same radii for every benchmark, uniform in [0, 1) (seeded): scaled per kernel.
std::vector<double> unit_radii(std::size_t n) {
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> r01(n);
  for (auto& v : r01) v = u(gen);
  return r01;
}

template <class K, int Dim, bool Gradient>
void kernel_eval(benchmark::State& state, const std::vector<double>& r01) {
  const double h = 1.3e-4;  // a typical SI smoothing length [m]
  std::vector<double> r(r01.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = r01[i] * 1.1 * K::support * h;
  for (auto _ : state) {
    double sum = 0;
    for (const double ri : r) {
      if constexpr (Gradient)
        sum += K::template dW<Dim>(ri, h);
      else
        sum += K::template W<Dim>(ri, h);
    }
    benchmark::DoNotOptimize(sum);
  }
  const double n = double(r.size());
  state.counters["evals_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["s_per_eval"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class K, int Dim>
void register_dim(const std::vector<double>& r01) {
  const std::string suffix = std::string("/") + K::name + "/" + std::to_string(Dim) + "d";
  // Wall-clock time, as the other benchmarks (single-threaded here, so CPU time is the same).
  const auto w = [&r01](benchmark::State& st) { kernel_eval<K, Dim, false>(st, r01); };
  const auto dw = [&r01](benchmark::State& st) { kernel_eval<K, Dim, true>(st, r01); };
  bench::with_min(benchmark::RegisterBenchmark(("W" + suffix).c_str(), w))->UseRealTime();
  bench::with_min(benchmark::RegisterBenchmark(("dW" + suffix).c_str(), dw))->UseRealTime();
}

template <class K>
void register_kernel(const std::vector<double>& r01) {
  register_dim<K, 1>(r01);
  register_dim<K, 2>(r01);
  register_dim<K, 3>(r01);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const bool smoke = bench::take_flag(argc, argv, "--smoke");
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  static const std::vector<double> r01 = unit_radii(smoke ? 20'000 : 4'000'000);
  register_kernel<shatter::kernel::CubicSpline>(r01);
  register_kernel<shatter::kernel::WendlandC2>(r01);
  register_kernel<shatter::kernel::WendlandC4>(r01);
  benchmark::AddCustomContext("radii_per_pass", std::to_string(r01.size()));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
