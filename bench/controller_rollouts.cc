#include "bench/controller_rollouts.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <time.h>

#include "bench/benchmark_flight.h"
#include "sim/rollout.h"

namespace quadtune {

namespace {

// CPU seconds of the calling thread, so that time another process takes from the core does
// not count.
double thread_cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// One law's batch on one plant: the bench flight with the law's default gains, `flights` times.
struct LawBatch {
  BenchmarkFlight flight;
  RolloutInputs in;
  std::vector<const RolloutInputs*> batch;
  std::vector<RolloutResult> results;

  LawBatch(ControllerKind law, PlantKind plant, int flights)
      : flight(plant), in(flight.inputs()), batch(flights, &in), results(flights) {
    flight.gains.controller = law;
    flight.gains.extra = default_extra_gains(law);
  }
  LawBatch(const LawBatch&) = delete;  // `in` and `batch` point into this object.

  // Seconds of thread CPU time for the batch.
  double time() {
    const double start = thread_cpu_now();
    fly_batch(batch.data(), batch.size(), results.data());
    return thread_cpu_now() - start;
  }
  void check_flown() const {
    for (const RolloutResult& r : results) {
      if (r.status != RolloutStatus::kOk) {
        throw std::runtime_error(fmt::format(
            "bench: the {} controller's bench flight on the {} plant ended at {} s ({}): its time "
            "is not a whole flight's",
            to_string(flight.gains.controller), to_string(flight.scenario.plant), r.failure_time_s,
            to_string(r.status)));
      }
    }
  }
};

}  // namespace

std::vector<ControllerRolloutTimes> time_controller_rollouts(int repetitions, int batch_flights) {
  const std::vector<ControllerKind> laws = all_controller_kinds();  // The seed's first.
  const std::size_t n = laws.size();
  std::vector<std::unique_ptr<LawBatch>> crazys, design;
  for (const ControllerKind law : laws) {
    crazys.push_back(std::make_unique<LawBatch>(law, PlantKind::kCrazyS, batch_flights));
    design.push_back(std::make_unique<LawBatch>(law, PlantKind::kDesign, batch_flights));
  }
  // seconds[plant][law][repetition]
  std::vector<std::vector<double>> seconds[2] = {std::vector<std::vector<double>>(n),
                                                 std::vector<std::vector<double>>(n)};
  for (int r = 0; r < repetitions; ++r) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t law = r % 2 == 0 ? k : n - 1 - k;
      seconds[0][law].push_back(crazys[law]->time());
      seconds[1][law].push_back(design[law]->time());
    }
  }
  std::vector<ControllerRolloutTimes> out;
  for (std::size_t law = 0; law < n; ++law) {
    crazys[law]->check_flown();
    design[law]->check_flown();
    ControllerRolloutTimes t;
    t.controller = laws[law];
    double* ms[2] = {&t.rollout_ms_crazys, &t.rollout_ms_design};
    double* ratio[2] = {&t.over_seed_crazys, &t.over_seed_design};
    for (int plant = 0; plant < 2; ++plant) {
      std::vector<double> ratios;
      for (int r = 0; r < repetitions; ++r) {
        ratios.push_back(seconds[plant][law][r] / seconds[plant][0][r]);
      }
      *ms[plant] = 1e3 * median_of(seconds[plant][law]) / batch_flights;
      *ratio[plant] = median_of(ratios);
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace quadtune
