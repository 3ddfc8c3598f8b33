// Speed of the mixing indices on large random beds, one core.
//   build/bench/mixing_bench
// Targets (issue 2): nearest-neighbour index, k = 12, 10^6 particles < 2 s; Lacey on a 20x20x20
// grid < 0.2 s.
#include <benchmark/benchmark.h>

#include <random>

#include "mixing/lacey.h"
#include "mixing/nearest_neighbour.h"
#include "peak_memory.h"

namespace {

mixing::ParticleBed random_bed(std::size_t n) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  mixing::ParticleBed bed;
  bed.positions.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = unit(rng), y = unit(rng), z = unit(rng);
    bed.positions.emplace_back(x, y, z);
    bed.species.push_back(unit(rng) < 0.5 ? 1 : 0);
    bed.radii.push_back(0.005);
  }
  return bed;
}

const mixing::ParticleBed& bed_of(std::size_t n) {
  static std::map<std::size_t, mixing::ParticleBed> beds;
  auto it = beds.find(n);
  if (it == beds.end()) it = beds.emplace(n, random_bed(n)).first;
  return it->second;
}

void report(benchmark::State& state, std::size_t particles) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * particles));
  state.counters["particles"] = static_cast<double>(particles);
  state.counters["peak_rss_MiB"] = bench::peak_resident_mib();
}

void BM_NearestNeighbourIndex(benchmark::State& state) {
  const auto& bed = bed_of(static_cast<std::size_t>(state.range(0)));
  const auto all = mixing::select_all(bed);
  for (auto _ : state) {
    benchmark::DoNotOptimize(mixing::nearest_neighbour_index(bed, all, {12}));
  }
  report(state, bed.size());
}
BENCHMARK(BM_NearestNeighbourIndex)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_LaceyIndex(benchmark::State& state) {
  const auto& bed = bed_of(static_cast<std::size_t>(state.range(0)));
  const auto all = mixing::select_all(bed);
  const mixing::Grid grid = mixing::CartesianGrid{{20, 20, 20}, {}};
  for (auto _ : state) benchmark::DoNotOptimize(mixing::lacey_index(bed, all, grid));
  report(state, bed.size());
}
BENCHMARK(BM_LaceyIndex)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_LaceyCylindrical(benchmark::State& state) {
  const auto& bed = bed_of(static_cast<std::size_t>(state.range(0)));
  const auto all = mixing::select_all(bed);
  const mixing::Grid grid = mixing::CylindricalGrid{{10, 16, 10}, {{0.5, 0, 0.5}, {0, 1, 0}}, {}};
  for (auto _ : state) benchmark::DoNotOptimize(mixing::lacey_index(bed, all, grid));
  report(state, bed.size());
}
BENCHMARK(BM_LaceyCylindrical)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
