// Google Benchmark view of the hot paths, one 65 s flight per iteration:
//   build/bench/quadtune_benchmarks [--benchmark_filter=...]
// `quadtune bench` gives the same figures as medians in one report.
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/benchmark_flight.h"
#include "bench/reference_design_flight.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

void BM_Rollout(benchmark::State& state, PlantKind plant) {
  const BenchmarkFlight flight(plant);
  const RolloutInputs in = flight.inputs();
  for (auto _ : state) benchmark::DoNotOptimize(fly(in));
  state.SetItemsProcessed(state.iterations() * flight.plant_steps());
}

void BM_BatchRollout(benchmark::State& state, PlantKind plant, BenchNoise noise) {
  const BenchmarkFlight flight(plant, noise);
  const RolloutInputs in = flight.inputs();
  std::vector<const RolloutInputs*> inputs(kBatchWidth, &in);
  std::vector<RolloutResult> results(kBatchWidth);
  for (auto _ : state) {
    fly_batch(inputs.data(), inputs.size(), results.data());
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * flight.plant_steps() * kBatchWidth);
}

void BM_ReferenceDesign(benchmark::State& state) {
  const BenchmarkFlight flight(PlantKind::kDesign);
  for (auto _ : state) benchmark::DoNotOptimize(reference::fly_design(flight.gains.kd, 0.0));
  state.SetItemsProcessed(state.iterations() * flight.plant_steps());
}

BENCHMARK_CAPTURE(BM_Rollout, crazys, PlantKind::kCrazyS)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rollout, design, PlantKind::kDesign)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, crazys, PlantKind::kCrazyS, BenchNoise::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, crazys_noisy, PlantKind::kCrazyS, BenchNoise::kTypicalOdometry)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, design, PlantKind::kDesign, BenchNoise::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceDesign)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadtune

BENCHMARK_MAIN();
