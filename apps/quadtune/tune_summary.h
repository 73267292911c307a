// What a tune says of itself: summary.json, rewritten at every checkpoint and last of the run's
// files (one saying "complete" vouches for the others), and the report printed at the end.
#pragma once

#include <chrono>
#include <optional>
#include <ostream>
#include <string>

#include "session/run_session.h"
#include "io/tune_job.h"
#include "io/tune_outputs.h"
#include "sweep/tune_validation.h"
#include "tuner/tune.h"

namespace quadtune {

// A tune's figures at the moment its files are written. `outcome` and `validation` are null until
// the search has ended and the best gains have been validated.
struct TuneRunFigures {
  const TuneJob& job;
  const SearchSpace& space;
  RunState state;
  long evaluations;         // In the history, replayed ones included.
  long reference_rollouts;  // The published set's flights before the search.
  double wall_time_s;
  const Evaluation& best;
  const Evaluation& published;
  const TuneOutcome* outcome;
  const Validation* validation;
};

// summary.json: the run, its best and the published set's evaluations and gains, the training
// scenarios, and once complete how the search, refinement and polish ended and the validation.
std::string tune_summary_json(const TuneRunFigures& figures);

// The report on stdout: what ran, the best cost and its terms against the published set's, how
// the search and refinement stopped, and the physical figures (tune_report).
void print_tune_result(std::ostream& out, const TuneRunFigures& figures);

// What a tune rewrites at each checkpoint and at its end: history.csv's new rows, best_gains.ini
// and summary.json, last, so that a summary saying "complete" vouches for the others. The
// outcome and the validation join once the search has ended and the best has been flown.
class TuneFiles {
 public:
  // `start`: when the run began, for the summary's wall time.
  TuneFiles(const RunSession& session, HistoryWriter& history, const TuneJob& job,
            const SearchSpace& space, const Evaluation& published, long reference_rollouts,
            std::chrono::steady_clock::time_point start);

  TuneRunFigures figures(RunState state, const Evaluation& best) const;
  // Throws std::runtime_error when a file cannot be written (a full disk), saying what the
  // folder still holds and how to go on from it.
  void write(RunState state, const Evaluation& best) const;

  std::optional<TuneOutcome> outcome;
  std::optional<Validation> validation;

 private:
  const RunSession& session_;
  HistoryWriter& history_;
  const TuneJob& job_;
  const SearchSpace& space_;
  const Evaluation& published_;
  long reference_rollouts_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace quadtune
