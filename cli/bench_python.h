// The bench's figure for Python (python_evaluate_over_native): one batch of candidates flown on
// the default tune's problem with eight training scenarios, once by tune's Evaluator in this
// process and once by quadtune.Problem.evaluate in /usr/bin/python3 (the package of the build
// tree, scripts/bench_python_evaluate.py), each the median of `repetitions` timings.
#pragma once

#include <string>

namespace quadtune {

// The script's text.
const char* bench_python_script();

struct PythonEvaluateTiming {
  bool measured = false;
  std::string note;  // Why not, when not measured.
  double native_ms = 0.0;
  double python_ms = 0.0;
  double python_over_native() const { return python_ms / native_ms; }
};

// Candidates x 8 scenarios on `threads` threads. Not measured (with the reason) when the
// package cannot be imported (a build without pybind11, an installed binary without its build
// tree) or its batch costs other than the native one did.
PythonEvaluateTiming time_python_evaluate(int candidates, int repetitions, int threads);

}  // namespace quadtune
