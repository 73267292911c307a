// The files of a tune's output folder, each written atomically (temporary file, then rename):
//   history.csv      a row per evaluation: index, cost, each term, failed flights, the 14 gains
//   best_gains.ini   loadable by --gains
//   summary.json     what ran and what it found
//   config.ini       every option of the run, loadable by --config (and by --resume)
//   scenario.ini     the flight options alone: simulate --config scenario.ini re-flies scenario 0
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tuner/evaluator.h"
#include "tuner/polish.h"
#include "tuner/tune.h"

namespace quadtune {

// The history grows by whole rows. The first checkpoint() writes the comment lines, the header
// row and the rows so far as a new file (atomically, core/atomic_file.h); each later one appends
// the rows added since and syncs the file, so that a checkpoint costs what it adds, not the whole
// history. The file on disk is always the last checkpoint's complete rows, followed, after a
// crash in the middle of an append, by part of the next ones: readers drop a last line without
// its '\n' (read_csv_log), and continuing() cuts it off. Only the rows since the last checkpoint
// are held in memory; the caller checkpoints once rows_due() (as well as every few seconds).

// The gains' columns are those of `controller` (the 14, then its own).
std::string history_header_row(ControllerKind controller = ControllerKind::kSeed);

class HistoryWriter {
 public:
  // A new history: the first checkpoint() writes the comment lines and the header row (a tune's
  // history_header_row() unless another is given, for a log of other rows).
  HistoryWriter(std::string path, const std::vector<std::string>& comment_lines,
                const std::string& header_row = history_header_row());
  // Continues the history at `path`, whose complete rows are `rows` rows; add() goes on at index
  // `rows`. What follows the last complete row (a row torn by a crash: the bytes after the last
  // '\n', or from a NUL byte on, where a file system extended the file before writing its data)
  // is cut off. Throws std::runtime_error naming the file and the cause.
  static HistoryWriter continuing(std::string path, long rows);

  // A tune history's row.
  void add(long index, const Evaluation& evaluation);
  // Any row, ending in '\n'.
  void add_row(const std::string& row);
  // Writes the rows added since the last checkpoint (a new history is written even when empty).
  // Throws std::runtime_error naming the file, the cause and the rows the file still holds.
  void checkpoint();
  long rows() const { return rows_; }
  // True once the rows held reach 1 MiB: memory stays at about 1 MiB however long the history.
  bool rows_due() const;

 private:
  explicit HistoryWriter(std::string path) : path_(std::move(path)) {}
  void append_pending();
  std::string path_;
  std::string pending_;
  long rows_ = 0;
  long written_rows_ = 0;          // In the file on disk.
  std::size_t written_bytes_ = 0;  // Of the file on disk: its complete rows.
  bool started_ = false;
  std::string header_;
};

// The columns of an evaluation in a history row, "cost,...,failed_flights,violating_flights", and
// its values in their shortest round-trip form; parse_evaluation_fields reads them back from
// fields[offset...] bit for bit (false when one is not a number or there are too few).
std::string evaluation_header();
std::string evaluation_fields(const Evaluation& evaluation);
bool parse_evaluation_fields(const std::vector<std::string>& fields, std::size_t offset,
                             Evaluation& evaluation);
// "gain_kp,gain_kd,...,gain_b4" (and the controller's own gains) and their values, likewise;
// parse reads the gains of gains.controller.
std::string gains_header(ControllerKind controller = ControllerKind::kSeed);
std::string gains_fields(const Gains& gains);
bool parse_gains_fields(const std::vector<std::string>& fields, std::size_t offset, Gains& gains);

// summary.json's "polish" object: whether Ceres ran, its iterations, termination and message (from
// its Solver::Summary), the rollouts it flew and J before and after.
std::string polish_json(const PolishResult& polish);

// summary.json's "refine" object: the algorithm, the refinement's step, evaluations, stop reason
// and detail (outcome.refine, which must be set) and, for several runs side by side, each run's
// in "runs" with its best cost.
std::string refine_json(const TuneOutcome& outcome, const std::string& algorithm);

// A history read back: its comment lines (without "# ") and its rows as evaluations, bit for bit
// what was written (numbers are written in their shortest round-trip form).
struct HistoryLog {
  std::vector<std::string> comments;
  std::vector<Evaluation> rows;
};
// Throws std::runtime_error naming the file and line for anything but a history as HistoryWriter
// writes it.
// Every row's gains fly `start`'s law and structure: history.csv holds the searched numbers, and
// a run's law and structure are its start gains' (config.ini).
HistoryLog read_history(const std::string& path, const Gains& start);

// A CSV log as HistoryWriter writes it: comment lines, `header_row`, then rows of `columns`
// fields whose first is the index 0, 1, 2, ... A last line without its '\n', or a line with a NUL
// byte and what follows it, is a row torn by a crash and left out. Throws std::runtime_error
// naming the file and line (and `what` the file should be) for anything else.
struct CsvLog {
  std::vector<std::string> comments;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> lines;  // The file line of each row.
};
CsvLog read_csv_log(const std::string& path, const std::string& header_row, std::size_t columns,
                    const std::string& what);

}  // namespace quadtune
