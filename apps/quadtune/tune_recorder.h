// What tune does with each evaluation as the search reports it: the history row written (a
// replayed row is there already), a checkpoint when one is due once the replay has caught up,
// the progress reported (to the context's callback, or on a terminal), and the best evaluation of
// the whole history kept.
#pragma once

#include <chrono>
#include <functional>
#include <vector>

#include "apps/quadtune/commands.h"
#include "io/tune_job.h"
#include "io/tune_outputs.h"
#include "tuner/tune.h"

namespace quadtune {

class TuneRecorder : public TuneObserver {
 public:
  // `replayed`: the rows of an interrupted run's history, which the search's first requests
  // replay; `planned`: the evaluations the run will make; `checkpoint`: writes the run's files,
  // given the best evaluation so far.
  TuneRecorder(HistoryWriter& history, const std::vector<Evaluation>& replayed, long planned,
               const TuneJob& job, std::function<void(const Evaluation&)> checkpoint,
               const CommandContext& context);

  void on_evaluation(long index, const Gains&, const Evaluation& e) override;
  void on_progress(long evaluations, const Evaluation&) override;

  // The best evaluation so far (the first of equal costs); unevaluated() before any.
  const Evaluation& best() const { return best_; }
  // Ends the progress line on a terminal.
  void finish() const;

 private:
  HistoryWriter& history_;
  long planned_;
  double checkpoint_interval_;
  long interrupt_after_;
  std::function<void(const Evaluation&)> checkpoint_;
  const CommandContext& context_;
  Evaluation best_ = unevaluated();
  long seen_ = 0;
  bool interactive_;
  std::chrono::steady_clock::time_point start_, last_checkpoint_, last_progress_;
};

}  // namespace quadtune
