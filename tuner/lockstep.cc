#include "tuner/lockstep.h"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

namespace quadtune {

namespace {

// Thrown into a run that is waiting for its costs when the rounds end early (the objective or
// another run threw); it unwinds the run's optimiser and never leaves this file.
struct Abandoned {};

struct Slot {
  // The posted request, valid while waiting.
  const std::vector<Eigen::VectorXd>* points = nullptr;
  std::vector<double>* costs = nullptr;
  bool waiting = false;    // A request is posted and not yet answered.
  bool asking = false;     // It asks whether to stop, and this round's poll is not yet made.
  bool done = false;       // minimize() has returned or thrown.
  bool abandoned = false;  // It threw because the rounds ended early: its error is not its own.
  OptimizerResult result;
  std::exception_ptr error;
};

class Rounds {
 public:
  Rounds(const BatchObjective& objective, const Box& bounds, std::vector<LockstepRun>& runs,
         const std::function<bool()>& stop_requested)
      : objective_(objective),
        bounds_(bounds),
        runs_(runs),
        stop_requested_(stop_requested),
        slots_(runs.size()) {}

  std::vector<OptimizerResult> run() {
    std::exception_ptr failure;
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      runs_[k].settings.stop_requested = stop_poll(slots_[k]);
      runs_[k].settings.on_new_best = nullptr;
    }
    std::vector<std::thread> threads;
    threads.reserve(runs_.size());
    try {
      for (std::size_t k = 0; k < runs_.size(); ++k) threads.emplace_back(&Rounds::fly, this, k);
      serve();
    } catch (...) {
      failure = std::current_exception();
    }
    {
      const std::lock_guard lock(mutex_);
      abandon_ = true;
    }
    answered_.notify_all();
    for (std::thread& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
    for (const Slot& s : slots_) {
      if (s.error && !s.abandoned) std::rethrow_exception(s.error);
    }
    std::vector<OptimizerResult> results;
    results.reserve(slots_.size());
    for (Slot& s : slots_) results.push_back(std::move(s.result));
    return results;
  }

 private:
  // The calling thread: a round whenever every run still going has posted its request.
  void serve() {
    std::vector<Eigen::VectorXd> batch;
    std::vector<double> costs;
    std::unique_lock lock(mutex_);
    for (;;) {
      posted_.wait(lock, [&] {
        return std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.asking; }) ||
               std::all_of(slots_.begin(), slots_.end(),
                           [](const Slot& s) { return s.done || s.waiting; });
      });
      if (std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.asking; })) {
        // The stop request is polled only when a run asks, before it asks for more points, as
        // it would be polled alone: a request after a run's last points does not cut it short.
        lock.unlock();
        const bool stop = stop_requested_ && stop_requested_();
        lock.lock();
        stop_ = stop_ || stop;
        polled_round_ = round_;
        for (Slot& s : slots_) s.asking = false;
        answered_.notify_all();
        continue;
      }
      // A run that threw ends the rounds; run() unwinds the others and rethrows its error.
      for (const Slot& s : slots_) {
        if (s.error) return;
      }
      if (std::all_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.done; })) return;
      batch.clear();
      for (const Slot& s : slots_) {
        if (s.waiting) batch.insert(batch.end(), s.points->begin(), s.points->end());
      }
      lock.unlock();
      costs.assign(batch.size(), std::numeric_limits<double>::quiet_NaN());
      objective_(batch, costs);
      lock.lock();
      std::size_t next = 0;
      for (Slot& s : slots_) {
        if (!s.waiting) continue;
        std::copy_n(costs.begin() + static_cast<std::ptrdiff_t>(next), s.points->size(),
                    s.costs->begin());
        next += s.points->size();
        s.waiting = false;
      }
      ++round_;
      answered_.notify_all();
    }
  }

  // A run's stop request: polled once a round, by the first run to ask, on the calling thread
  // (serve); the answer holds for the round.
  std::function<bool()> stop_poll(Slot& slot) {
    return [this, &slot] {
      std::unique_lock lock(mutex_);
      if (polled_round_ != round_ && !abandon_) {
        slot.asking = true;
        posted_.notify_one();
        answered_.wait(lock, [&] { return polled_round_ == round_ || abandon_; });
      }
      return stop_ || abandon_;
    };
  }

  // Run k's thread: its optimiser, with an objective that posts each request and waits. Nothing
  // may escape a thread, so everything it does is inside the try.
  void fly(std::size_t k) {
    Slot& slot = slots_[k];
    OptimizerResult result;
    std::exception_ptr error;
    try {
      const LockstepRun& run = runs_[k];
      const BatchObjective post = [&](const std::vector<Eigen::VectorXd>& points,
                                      std::vector<double>& costs) {
        std::unique_lock lock(mutex_);
        slot.points = &points;
        slot.costs = &costs;
        slot.waiting = true;
        posted_.notify_one();
        answered_.wait(lock, [&] { return !slot.waiting || abandon_; });
        if (slot.waiting) {
          slot.waiting = false;
          slot.abandoned = true;
          throw Abandoned{};
        }
      };
      result = run.optimizer->minimize(post, run.start, bounds_, run.settings);
    } catch (...) {
      error = std::current_exception();
    }
    // A mutex that cannot be locked here is a broken invariant, not an error to report.
    const std::lock_guard lock(mutex_);
    slot.result = std::move(result);
    slot.error = error;
    slot.done = true;
    posted_.notify_one();
  }

  const BatchObjective& objective_;
  const Box& bounds_;
  std::vector<LockstepRun>& runs_;
  const std::function<bool()>& stop_requested_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable posted_;    // To the calling thread: a run posted or ended.
  std::condition_variable answered_;  // To the runs: costs are back, or the rounds ended.
  bool abandon_ = false;
  bool stop_ = false;       // A poll returned true; it holds for every later round.
  long round_ = 0;          // Rounds served.
  long polled_round_ = -1;  // The round the last poll was made before.
};

}  // namespace

std::vector<OptimizerResult> minimize_in_lockstep(const BatchObjective& objective,
                                                  const Box& bounds, std::vector<LockstepRun> runs,
                                                  const std::function<bool()>& stop_requested) {
  return Rounds(objective, bounds, runs, stop_requested).run();
}

}  // namespace quadtune
