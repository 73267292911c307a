#include "pareto/gain_search.h"

namespace quadtune {

GainPoint gain_point(const Evaluator& evaluator, const std::vector<GainObjective>& objectives,
                     const Gains& gains, const std::vector<RolloutResult>& flights, long index) {
  const TuningProblem& problem = evaluator.problem();
  GainPoint p;
  p.index = index;
  p.evaluation = evaluator.combine(gains, flights.data());
  p.worst_tracking_m = worst_tracking(flights);
  p.cvar_tracking_m = cvar_tracking(flights, problem.cvar_alpha);
  for (const GainObjective o : objectives) {
    p.values.push_back(objective_value(o, p.evaluation, p.worst_tracking_m, p.cvar_tracking_m));
  }
  p.fitness = penalised_fitness(objectives, p.values, p.evaluation, problem.weights);
  return p;
}

BatchFitness gain_fitness(Evaluator& evaluator, const SearchSpace& space,
                          const std::vector<GainObjective>& objectives,
                          std::function<void(const std::vector<GainPoint>&)> sink) {
  return [&evaluator, &space, objectives, sink = std::move(sink)](
             const std::vector<Eigen::VectorXd>& points, long first_index) {
    std::vector<Gains> candidates;
    for (const Eigen::VectorXd& u : points) candidates.push_back(space.to_gains(u));
    const std::vector<RolloutResult> flights = evaluator.fly_batch(candidates, first_index);
    const std::size_t n = evaluator.problem().scenarios.size();
    std::vector<GainPoint> batch;
    std::vector<std::vector<double>> fitness;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const std::vector<RolloutResult> own(flights.begin() + static_cast<long>(c * n),
                                           flights.begin() + static_cast<long>((c + 1) * n));
      batch.push_back(gain_point(evaluator, objectives, candidates[c], own,
                                 first_index + static_cast<long>(c)));
      fitness.push_back(batch.back().fitness);
    }
    if (sink) sink(batch);
    return fitness;
  };
}

MooResult run_gain_search(Evaluator& evaluator, const SearchSpace& space,
                          const std::vector<GainObjective>& objectives, MooSettings settings,
                          const ParetoRecordSink& sink, const GenerationObserver& observer) {
  settings.initial_points = {space.start_coordinates()};
  int generation = 0;  // Of the batches being flown.
  const auto records = [&](const std::vector<GainPoint>& batch) {
    std::vector<ParetoRecord> tagged;
    for (const GainPoint& p : batch) tagged.push_back({p, generation});
    if (sink) sink(tagged);
  };
  return run_moo(gain_fitness(evaluator, space, objectives, records),
                 static_cast<int>(objectives.size()), space.unit_box(), settings,
                 [&](int done, const MooResult& now) {
                   generation = done + 1;
                   if (observer) observer(done, now);
                 });
}

}  // namespace quadtune
