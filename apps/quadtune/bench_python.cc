#include "apps/quadtune/bench_python.h"

#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "apps/quadtune/python_script.h"
#include "io/tune_job.h"
#include "core/gains.h"
#include "tuner/evaluator.h"

namespace quadtune {

PythonEvaluateTiming time_python_evaluate(int candidates, int repetitions, int threads) {
  PythonEvaluateTiming t;
  // The problem quadtune.Problem(scenarios=8, threads=...) builds: tune's own reading of it.
  TuneJob job =
      read_job(read_tune_arguments({"--scenarios", "8", "--threads", std::to_string(threads)}));
  set_reference_scales(job);
  // Row i: the start gains times 1 + 0.01 i, as the script builds them.
  std::vector<Gains> batch(candidates, job.flight.gains);
  const std::vector<double> start = gain_values(job.flight.gains);
  for (int i = 0; i < candidates; ++i) {
    std::vector<double> row = start;
    for (double& g : row) g *= 1.0 + 0.01 * i;
    set_gain_values(batch[i], row);
  }
  // The batch's costs, for the check that Python flew what tune's Evaluator flies.
  Evaluator evaluator(job.problem, threads);
  double cost_sum = 0.0;
  for (const Evaluation& e : evaluator.evaluate(batch, 0)) cost_sum += e.cost;

  const ScratchFolder scratch;
  const ScriptRun run =
      run_embedded_script({"bench_python_evaluate.py", bench_python_script()}, scratch.path(),
                          {QUADTUNE_PYTHON_PACKAGE_PARENT, std::to_string(candidates),
                           std::to_string(repetitions), std::to_string(threads)});
  if (run.exit_code != 0) {
    // Exit 3: the package is not there (its line says so), which is no matter of matplotlib.
    t.note = run.exit_code == 3 ? run.output : run.failure();
    return t;
  }
  double python_sum = 0.0;
  std::istringstream words(run.output.substr(run.output.rfind('\n') + 1));
  if (!(words >> t.python_ms >> t.native_ms >> t.ratio >> python_sum)) {
    t.note = fmt::format("the script printed {}", run.output);
    return t;
  }
  if (python_sum != cost_sum) {
    t.note = fmt::format("Problem.evaluate's batch cost {} in all, the Evaluator's {}", python_sum,
                         cost_sum);
    return t;
  }
  t.measured = true;
  return t;
}

}  // namespace quadtune
