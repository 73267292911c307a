// A tuning run: an optimiser over the search space, every candidate flown on every scenario,
// an optional Ceres polish, and every evaluation reported in order.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tuner/evaluator.h"
#include "tuner/optimizer.h"
#include "tuner/polish.h"
#include "tuner/search_space.h"

namespace quadtune {

// The initial step of a CMA-ES refinement unless one is given, as a share of each coordinate's
// [0, 1] range: small, since the refinement starts inside the basin the search found.
inline constexpr double kCmaesRefineStep = 0.01;

struct TuneSettings {
  std::string algorithm = "cmaes";
  // Flights in all, search plus polish (the evaluations are this over the training scenarios).
  long budget_rollouts = 16000;
  // CMA-ES population. 16 rather than CMA-ES's own 4 + floor(3 ln 11) = 11: a larger population
  // is the standard remedy for a rugged landscape (the rotor clamp and the failure cliff make
  // this one rugged), and 16 flights fill whole batches of eight lanes (four without AVX-512)
  // on two threads, so a generation of 16 takes no longer than one of 11 would. 0 means
  // CMA-ES's default.
  int population = 16;
  std::uint64_t seed = 1;
  double initial_step_fraction = 0.15;  // Of each coordinate's [0, 1] range.
  // The refinement: after the global search, a local search (an NLopt algorithm; "" for none)
  // from the search's best point with refine_share of the budget, on the whole cost. The global
  // search minimises the cost without the nominal plant's saturation budget
  // (Evaluation::nominal_excess) and the refinement with it: priced from the start, the budget
  // steers CMA-ES away from the tight, saturating basin where the best gains lie (into gains
  // five times worse at tracking); priced once that basin is found, a local search trades the
  // last points of saturation inside it (README, "The default tune"). Every evaluation's cost,
  // and so the best, includes the budget.
  // "cmaes" refines with a CMA-ES of `population` and a small step from the search's best: its
  // generations fly whole batches in parallel, where each step of an Sbplx run flies one
  // candidate, so it suits many workers (threads, MPI ranks); it ends dearer than Sbplx on most
  // seeds (results/refinements; README, "The default tune").
  std::string refine_algorithm = "sbplx";
  double refine_share = 0.2;
  // The refinement's initial step, as initial_step_fraction; 0: initial_step_fraction for an
  // NLopt refinement, kCmaesRefineStep for CMA-ES.
  double refine_step_fraction = 0.0;
  // An NLopt refinement in this many runs side by side (tuner/lockstep.h), each from the search's
  // best on an equal share of the refinement's budget (never more runs than evaluations), run k
  // with 2^k times its initial step while that stays within the range, past it the first run's
  // step halved once more for each further run, so that no two runs fly alike; the best of them
  // is the refinement's. One run asks for one candidate a step,
  // whose eight flights fill only half of two threads' lanes; two runs ask for two, which fill
  // them, so the refinement scales with the threads as the search does (results/refinements
  // compares one run with two). Ignored by a cmaes refinement, whose generations are batches
  // already.
  int refine_runs = 2;
  bool polish = false;
  double polish_share = 0.2;             // Of the budget, kept for the polish.
  PolishSettings polish_settings;        // Its max_rollouts is set from the share.
  std::function<bool()> stop_requested;  // Polled between batches, the polish's included.
  // Resume by deterministic replay. The first replay.size() evaluations are answered from this
  // log (the history of an earlier run with the same settings) instead of being flown: the
  // optimiser runs from the start with the same seed, so it asks for the same candidates, and
  // each request is checked bit for bit against the logged gains. Since NLopt's state cannot be
  // saved, this is what makes a resumed run of every algorithm end exactly like an uninterrupted
  // one. The last logged evaluation is flown again first and must reproduce its logged cost (the
  // simulator has not changed); polish evaluations are flown again (their residuals are not
  // logged) and must reproduce theirs. Any difference throws ReplayMismatch.
  std::span<const Evaluation> replay;
};

// A replayed run asked for, or flew, something other than its log holds: the log was written by
// other code or with other settings.
struct ReplayMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "" when `requested` is, bit for bit, what `logged` holds: the same law and every gain it flies,
// the 14 and its own (Gains::extra), each a value the search may have chosen; else the first
// difference ("alpha1 = 2 where the log holds 3").
std::string gains_difference(const Gains& requested, const Gains& logged);

// Receives every evaluation in index order, from the thread that called run_tune; replayed ones
// (index < settings.replay.size()) too.
class TuneObserver {
 public:
  virtual ~TuneObserver() = default;
  virtual void on_evaluation(long index, const Gains& gains, const Evaluation& evaluation) = 0;
  // After each batch: evaluations so far and the best one.
  virtual void on_progress(long /*evaluations*/, const Evaluation& /*best*/) {}
};

struct TuneOutcome {
  Evaluation best;
  Eigen::VectorXd best_point;
  long evaluations = 0;
  long rollouts = 0;  // Flights of the search and polish, replayed ones included.
  long replayed = 0;  // Evaluations answered from settings.replay.
  OptimizerResult search;
  // The refinement as one result: with several runs (TuneSettings::refine_runs), the best run's
  // point, cost and stop reason, the evaluations of them all, and each run's detail.
  std::optional<OptimizerResult> refine;
  double refine_step_fraction = 0.0;  // The step the refinement (its first run) started with.
  struct RefineRun {
    double step_fraction;  // Its initial step.
    OptimizerResult result;
  };
  std::vector<RefineRun> refine_runs;  // Each of several runs, in run order; empty for one.
  std::optional<PolishResult> polish;
  bool stopped_early = false;  // stop_requested() ended the run.
};

// Throws std::invalid_argument for bad settings (unknown algorithm, budget below one
// evaluation), ReplayMismatch, and rethrows anything the rollouts throw.
TuneOutcome run_tune(Evaluator& evaluator, const SearchSpace& space, const TuneSettings& settings,
                     TuneObserver& observer);

}  // namespace quadtune
