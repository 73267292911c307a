#include "apps/quadtune/tune_recorder.h"

#include <signal.h>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

namespace quadtune {

TuneRecorder::TuneRecorder(HistoryWriter& history, const std::vector<Evaluation>& replayed,
                           long planned, const TuneJob& job,
                           std::function<void(const Evaluation&)> checkpoint,
                           const CommandContext& context)
    : history_(history),
      planned_(planned),
      checkpoint_interval_(job.checkpoint_seconds),
      interrupt_after_(job.interrupt_after),
      checkpoint_(std::move(checkpoint)),
      context_(context),
      interactive_(context.shows_progress_line()),
      start_(std::chrono::steady_clock::now()),
      last_checkpoint_(start_),
      last_progress_(start_) {
  // What the uninterrupted run had found after these rows (the first of equal costs).
  for (const Evaluation& e : replayed) {
    if (e.cost < best_.cost) best_ = e;
  }
}

void TuneRecorder::on_evaluation(long index, const Gains&, const Evaluation& e) {
  if (index > history_.rows()) {
    throw std::logic_error(
        fmt::format("evaluation {} reported after {} rows", index, history_.rows()));
  }
  if (index == history_.rows()) history_.add(index, e);  // Replayed rows are there already.
  if (e.cost < best_.cost) best_ = e;
  seen_ = index + 1;
  if (interrupt_after_ > 0 && seen_ == interrupt_after_) ::raise(SIGINT);
}

void TuneRecorder::on_progress(long evaluations, const Evaluation&) {
  const auto now = std::chrono::steady_clock::now();
  const bool caught_up = seen_ >= history_.rows();
  const bool due =
      std::chrono::duration<double>(now - last_checkpoint_).count() >= checkpoint_interval_ ||
      history_.rows_due();
  if (caught_up && due) {
    checkpoint_(best_);
    last_checkpoint_ = now;
  }
  if (context_.progress) context_.progress({evaluations, planned_, best_.cost});
  if (interactive_ && now - last_progress_ > std::chrono::milliseconds(200)) {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = evaluations > 0 ? elapsed * (planned_ - evaluations) / evaluations : 0.0;
    fmt::print(*context_.err, "\r  {:>6}/{} evaluations  best cost {:.5g}  ETA {:.0f} s   ",
               evaluations, planned_, best_.cost, std::max(eta, 0.0));
    last_progress_ = now;
  }
}

void TuneRecorder::finish() const {
  if (interactive_) fmt::print(*context_.err, "\n");
}

}  // namespace quadtune
