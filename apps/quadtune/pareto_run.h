// A pareto run's state as the search reports it, and the files and report made from it: all.csv
// growing by whole rows, the front so far (pareto/gain_front.h: the records of its members only,
// all.csv holds the rest on disk), checkpoints between generations, and front.csv, knee.ini and
// summary.json rewritten at each, the summary last so that one saying "complete" vouches for the
// others.
#pragma once

#include <chrono>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/quadtune/commands.h"
#include "apps/quadtune/pareto_job.h"
#include "apps/quadtune/pareto_outputs.h"
#include "io/tune_outputs.h"
#include "pareto/gain_front.h"
#include "pareto/moo_search.h"
#include "session/run_session.h"

namespace quadtune {

// The published set and the --mark sets as the run flew them on the training plants.
struct ParetoReferences {
  GainPoint published;
  std::vector<GainPoint> marks;
  long rollouts = 0;  // Their flights, before the search.
};

class ParetoRun {
 public:
  // `log`: an interrupted run's rows, which the search's first requests replay; `header`: the
  // comment lines front.csv begins with, as all.csv does.
  ParetoRun(const RunSession& session, HistoryWriter& all, const ParetoJob& job,
            const std::vector<std::string>& header, const ParetoLog& log,
            ParetoReferences references, std::chrono::steady_clock::time_point start,
            const CommandContext& context);

  // Each evaluated batch: its rows in all.csv, the front, and the test hook's signal.
  void add_batch(const std::vector<ParetoRecord>& batch);
  // After the initial population and each generation: the hypervolume's history, a checkpoint
  // when due once the replay has caught up, and the progress.
  void end_generation(int done, const MooResult& now);
  // The replayed rows [first, first + count) of the log, as the replayed run reaches them.
  void add_replayed(long first, long count);

  // front.csv, knee.ini and summary.json for a run in `state`.
  void write(RunState state) const;
  // The held-out validation of the front's points, shown in front.csv from then on.
  void validate_front();
  // The report on stdout: what ran, the front's extent against the published set, the knee.
  void print_result(std::ostream& out, bool complete) const;

  const FrontState& state() const { return state_; }

 private:
  std::string summary_json(RunState state, const std::vector<const ParetoRecord*>& front,
                           std::optional<std::size_t> knee) const;

  const RunSession& session_;
  HistoryWriter& all_;
  const ParetoJob& job_;
  const std::vector<std::string>& header_;
  const ParetoLog& log_;
  ParetoReferences references_;
  const CommandContext& context_;
  long planned_;
  std::chrono::steady_clock::time_point start_, last_checkpoint_;

  FrontState state_;  // Replayed rows join it as the replayed run reaches them.
  // Whether hv_history_ is kept (hypervolume_by_generation).
  bool hypervolume_history_;
  std::vector<std::pair<long, double>> hv_history_;  // (rollouts, hypervolume) per generation.
  int completed_generations_ = 0;
  long seen_;
  std::vector<ValidationSummary> validation_;
};

}  // namespace quadtune
