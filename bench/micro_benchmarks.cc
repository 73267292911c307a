// Google Benchmark view of the hot paths, one 65 s flight per iteration (the odometry noise's
// normal deviates alone: 20,000 control periods per iteration):
//   build/bench/quadtune_benchmarks [--benchmark_filter=...]
// `quadtune bench` gives the flights' figures as medians in one report.
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/benchmark_flight.h"
#include "bench/reference_design_flight.h"
#include "core/lane_random.h"
#include "core/lanes.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

void BM_Rollout(benchmark::State& state, PlantKind plant) {
  const BenchmarkFlight flight(plant);
  const RolloutInputs in = flight.inputs();
  for (auto _ : state) benchmark::DoNotOptimize(fly(in));
  state.SetItemsProcessed(state.iterations() * flight.plant_steps());
}

// A group of `width` flights in lock step: kBatchWidth (a tune's search) or kNarrowBatchWidth
// (a batch cut for more workers than full groups, as the refinement's eight flights on two);
// `delay_steps` control periods between command and motors (a perturbed training plant's).
void BM_BatchRollout(benchmark::State& state, PlantKind plant, BenchNoise noise, std::size_t width,
                     int delay_steps) {
  BenchmarkFlight flight(plant, noise);
  flight.scenario.disturbances.control_delay_steps = delay_steps;
  const RolloutInputs in = flight.inputs();
  std::vector<const RolloutInputs*> inputs(width, &in);
  std::vector<RolloutResult> results(width);
  for (auto _ : state) {
    fly_batch(inputs.data(), inputs.size(), results.data());
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * flight.plant_steps() *
                          static_cast<std::int64_t>(width));
}

// The noisy group with a noise seed per flight (a candidate's plants, as a refinement flies
// them): the lanes draw their own deviates.
void BM_BatchRolloutOwnSeeds(benchmark::State& state, PlantKind plant) {
  const OwnSeedFlights group(BenchmarkFlight(plant, BenchNoise::kTypicalOdometry), kBatchWidth);
  std::vector<RolloutResult> results(group.batch.size());
  for (auto _ : state) {
    fly_batch(group.batch.data(), group.batch.size(), results.data());
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * group.flights[0].plant_steps() *
                          static_cast<std::int64_t>(group.batch.size()));
}

void BM_ReferenceDesign(benchmark::State& state) {
  const BenchmarkFlight flight(PlantKind::kDesign);
  for (auto _ : state) benchmark::DoNotOptimize(reference::fly_design(flight.gains.kd, 0.0));
  state.SetItemsProcessed(state.iterations() * flight.plant_steps());
}

// The odometry noise's draws for a batch's lanes (twelve deviates a control period), with one
// seed for all lanes (a tune's candidates on one plant) or a seed each (a candidate's plants, a
// validation). Per iteration 20,000 control periods, so that callgrind's instructions per
// iteration are those of a fixed amount of work.
void BM_OdometryNormals(benchmark::State& state, bool shared_seed) {
  using T = Lanes<static_cast<int>(kBatchWidth)>;
  constexpr long kPeriods = 20000;
  std::uint64_t seeds[kLaneCount<T>];
  for (int l = 0; l < kLaneCount<T>; ++l) seeds[l] = shared_seed ? 42 : 42 + l;
  LaneNormals<T> normals(seeds);
  for (auto _ : state) {
    T sum = T(0.0);
    for (long p = 0; p < kPeriods; ++p) {
      T twelve[12];
      normals.next(twelve);
      for (const T& x : twelve) sum = sum + x;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPeriods);  // Control periods.
}

BENCHMARK_CAPTURE(BM_Rollout, crazys, PlantKind::kCrazyS)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rollout, design, PlantKind::kDesign)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, crazys, PlantKind::kCrazyS, BenchNoise::kNone, kBatchWidth, 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, crazys_narrow, PlantKind::kCrazyS, BenchNoise::kNone,
                  kNarrowBatchWidth, 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, crazys_delayed, PlantKind::kCrazyS, BenchNoise::kNone,
                  kBatchWidth, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, crazys_noisy, PlantKind::kCrazyS, BenchNoise::kTypicalOdometry,
                  kBatchWidth, 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRolloutOwnSeeds, crazys_noisy_own_seeds, PlantKind::kCrazyS)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchRollout, design, PlantKind::kDesign, BenchNoise::kNone, kBatchWidth, 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceDesign)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdometryNormals, shared_seed, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OdometryNormals, own_seeds, false)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadtune

BENCHMARK_MAIN();
