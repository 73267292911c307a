// The bench's figure for Python (python_evaluate_over_native): one batch of candidates flown on
// the default tune's problem with eight training scenarios by quadtune.Problem.evaluate in
// /usr/bin/python3 (the package of the build tree, scripts/bench_python_evaluate.py), each call
// timed from Python and, inside it, the time tune's Evaluator took; the ratio of the two, call by
// call, is the binding's overhead, free of what else the machine does (the medians of
// `repetitions` calls). The batch's costs must be those of tune's Evaluator in this process.
#pragma once

#include <string>

namespace quadtune {

// The script's text.
const char* bench_python_script();

struct PythonEvaluateTiming {
  bool measured = false;
  std::string note;        // Why not, when not measured.
  double python_ms = 0.0;  // A call of Problem.evaluate, from Python.
  double native_ms = 0.0;  // Tune's Evaluator inside it.
  double ratio = 0.0;      // The two, call by call: the median.
  double python_over_native() const { return ratio; }
};

// Candidates x 8 scenarios on `threads` threads. Not measured (with the reason) when the
// package cannot be imported (a build without pybind11, an installed binary without its build
// tree) or its batch costs other than the native one did.
PythonEvaluateTiming time_python_evaluate(int candidates, int repetitions, int threads);

}  // namespace quadtune
