#include "io/tune_outputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/atomic_file.h"
#include "io/columns.h"
#include "io/json.h"

namespace quadtune {

namespace {

// A history row's fields between the index and the gains, each a field of the evaluation, in the
// order of its header: the cost, its terms, the nominal excess and every metric (io/columns.h),
// so that a replayed evaluation is the evaluation flown, bit for bit. One list for the header,
// the writer and the reader.
std::vector<double*> evaluation_values(Evaluation& e) {
  std::vector<double*> values = {&e.cost};
  for (const CostTermColumn& c : cost_term_columns()) values.push_back(&(e.terms.*c.term));
  values.push_back(&e.nominal_excess);
  for (const MetricColumn& c : metric_columns()) values.push_back(&c.field(e.metrics));
  return values;
}
// The evaluation's values, failed_flights, violating_flights.
const std::size_t kEvaluationFieldCount =
    1 + cost_term_columns().size() + 1 + metric_columns().size() + 2;
// index, the evaluation's fields, the gains.
std::size_t history_columns(ControllerKind controller) {
  return 1 + kEvaluationFieldCount + gain_names(controller).size();
}

template <typename T>
bool parse_field(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ec == std::errc() && ptr == end;
}

}  // namespace

std::string evaluation_header() {
  std::string row = fmt::format("{},", kCostColumn);
  for (const CostTermColumn& c : cost_term_columns()) row += fmt::format("{},", c.name);
  row += fmt::format("{},", kNominalExcessColumn);
  for (const MetricColumn& c : metric_columns()) row += fmt::format("{},", c.name);
  return row + "failed_flights,violating_flights";
}

std::string evaluation_fields(const Evaluation& evaluation) {
  std::string row;
  auto out = std::back_inserter(row);
  Evaluation e = evaluation;  // The column accessors take a mutable evaluation.
  for (const double* value : evaluation_values(e)) fmt::format_to(out, "{},", *value);
  fmt::format_to(out, "{},{}", e.failed_flights, e.violating_flights);
  return row;
}

bool parse_evaluation_fields(const std::vector<std::string>& fields, std::size_t offset,
                             Evaluation& e) {
  if (fields.size() < offset + kEvaluationFieldCount) return false;
  bool ok = true;
  std::size_t f = offset;
  for (double* value : evaluation_values(e)) ok = ok && parse_field(fields[f++], *value);
  ok = ok && parse_field(fields[f++], e.failed_flights);
  ok = ok && parse_field(fields[f++], e.violating_flights);
  return ok;
}

std::string gains_header(ControllerKind controller) {
  std::string row;
  for (const std::string_view name : gain_names(controller))
    row += fmt::format("{}{}", row.empty() ? "" : ",", gain_column(name));
  return row;
}

std::string gains_fields(const Gains& gains) {
  std::string row;
  for (const double g : gain_values(gains)) row += fmt::format("{}{}", row.empty() ? "" : ",", g);
  return row;
}

bool parse_gains_fields(const std::vector<std::string>& fields, std::size_t offset, Gains& gains) {
  const std::size_t count = gain_names(gains.controller).size();
  if (fields.size() < offset + count) return false;
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (!parse_field(fields[offset + i], values[i])) return false;
  }
  set_gain_values(gains, values);
  return true;
}

std::string history_header_row(ControllerKind controller) {
  return "index," + evaluation_header() + "," + gains_header(controller) + "\n";
}

std::string refine_json(const TuneOutcome& outcome, const std::string& algorithm) {
  auto run_json = [](JsonObject& o, double step, const OptimizerResult& r) -> JsonObject& {
    return o.add("step", step)
        .add("evaluations", r.evaluations)
        .add("stop_reason", to_string(r.stop_reason))
        .add("detail", r.detail);
  };
  JsonObject o;
  o.add("algorithm", algorithm);
  run_json(o, outcome.refine_step_fraction, *outcome.refine);
  if (!outcome.refine_runs.empty()) {
    std::vector<std::string> runs;
    for (const TuneOutcome::RefineRun& run : outcome.refine_runs) {
      JsonObject k;
      run_json(k, run.step_fraction, run.result).add("best_cost", run.result.best_cost);
      runs.push_back(k.str(false));
    }
    o.add_raw("runs", fmt::format("[{}]", fmt::join(runs, ", ")));
  }
  return o.str(false);
}

std::string polish_json(const PolishResult& p) {
  JsonObject o;
  o.add("ran", p.ran)
      .add("improved", p.improved)
      .add("iterations", p.iterations)
      .add("accepted_steps", p.successful_steps)
      .add("termination", p.termination)
      .add("message", p.message)
      .add("rollouts", static_cast<std::int64_t>(p.rollouts))
      .add("cost_before", p.cost_before)
      .add("cost_after", p.cost_after);
  if (p.ran) {
    o.add("ceres_initial_cost", p.ceres_initial_cost).add("ceres_final_cost", p.ceres_final_cost);
  }
  return o.str(false);
}

HistoryWriter::HistoryWriter(std::string path, const std::vector<std::string>& comment_lines,
                             const std::string& header_row)
    : path_(std::move(path)) {
  for (const std::string& line : comment_lines) header_ += "# " + line + "\n";
  header_ += header_row;
}

HistoryWriter HistoryWriter::continuing(std::string path, long rows) {
  HistoryWriter writer(std::move(path));
  writer.rows_ = rows;
  writer.written_rows_ = rows;
  writer.started_ = true;
  // The complete rows end at the last '\n' before the first NUL byte, if any.
  std::ifstream in(writer.path_, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", writer.path_));
  std::vector<char> block(std::size_t{1} << 16);
  std::size_t offset = 0;
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    const auto end = std::find(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n), '\0');
    const auto last = std::find(std::make_reverse_iterator(end), block.rend(), '\n');
    if (last != block.rend()) writer.written_bytes_ = offset + (last.base() - block.begin());
    offset += n;
    if (end != block.begin() + static_cast<std::ptrdiff_t>(n)) break;
  }
  in.close();
  std::error_code ec;
  if (std::filesystem::file_size(writer.path_, ec) != writer.written_bytes_ && !ec) {
    if (::truncate(writer.path_.c_str(), static_cast<off_t>(writer.written_bytes_)) != 0) {
      throw std::runtime_error(fmt::format("cannot cut the torn last row off {}: {}", writer.path_,
                                           std::strerror(errno)));
    }
  }
  return writer;
}

bool HistoryWriter::rows_due() const { return pending_.size() >= std::size_t{1} << 20; }

void HistoryWriter::add(long index, const Evaluation& evaluation) {
  add_row(fmt::format("{},{},{}\n", index, evaluation_fields(evaluation),
                      gains_fields(evaluation.gains)));
}

void HistoryWriter::add_row(const std::string& row) {
  pending_ += row;
  ++rows_;
}

void HistoryWriter::checkpoint() {
  if (started_ && pending_.empty()) return;  // The file on disk is already complete.
  if (!started_) {
    write_file_atomically(path_, header_ + pending_);
    written_bytes_ = header_.size() + pending_.size();
    started_ = true;
  } else {
    append_pending();
  }
  written_rows_ = rows_;
  pending_.clear();
  pending_.shrink_to_fit();
}

void HistoryWriter::append_pending() {
  // Written at the end of the complete rows, so that what an earlier failed append left there
  // is overwritten, and cut back to them if this one fails.
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  int error = fd < 0 ? errno : 0;
  const char* data = pending_.data();
  std::size_t left = pending_.size();
  auto offset = static_cast<off_t>(written_bytes_);
  while (error == 0 && left > 0) {
    const ssize_t n = ::pwrite(fd, data, left, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : EIO;
      break;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
    offset += n;
  }
  if (error == 0 && ::fdatasync(fd) != 0) error = errno;
  if (error != 0 && fd >= 0) {
    // Back to the complete rows; should this fail too, the next reader drops the torn ones.
    [[maybe_unused]] const int cut = ::ftruncate(fd, static_cast<off_t>(written_bytes_));
  }
  if (fd >= 0 && ::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
  if (error != 0) {
    throw std::runtime_error(
        fmt::format("appending to {} failed: {}; it keeps the {} rows of its last checkpoint",
                    path_, std::strerror(error), written_rows_));
  }
  written_bytes_ += pending_.size();
}

CsvLog read_csv_log(const std::string& path, const std::string& header_row, std::size_t columns,
                    const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", path));
  CsvLog log;
  std::string line;
  bool header_seen = false;
  for (long number = 1; std::getline(in, line); ++number) {
    // A row torn by a crash (see HistoryWriter): it and anything after it were never complete.
    if (in.eof() || line.find('\0') != std::string::npos) break;
    const std::string at = fmt::format("{} line {}", path, number);
    if (!header_seen && line.rfind("# ", 0) == 0) {
      log.comments.push_back(line.substr(2));
      continue;
    }
    if (!header_seen) {
      if (line + "\n" != header_row) {
        throw std::runtime_error(fmt::format("{}: not the header row of {}", at, what));
      }
      header_seen = true;
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (fields.size() != columns) {
      throw std::runtime_error(
          fmt::format("{}: {} fields where a row of {} has {}", at, fields.size(), what, columns));
    }
    long index = -1;
    if (!parse_field(fields[0], index)) {
      throw std::runtime_error(fmt::format("{}: the index is not a number", at));
    }
    if (index != static_cast<long>(log.rows.size())) {
      throw std::runtime_error(
          fmt::format("{}: index {} where {} comes next", at, index, log.rows.size()));
    }
    log.rows.push_back(std::move(fields));
    log.lines.push_back(number);
  }
  if (!header_seen) throw std::runtime_error(fmt::format("{}: no header row", path));
  return log;
}

HistoryLog read_history(const std::string& path, const Gains& start) {
  const ControllerKind controller = start.controller;
  CsvLog csv =
      read_csv_log(path, history_header_row(controller), history_columns(controller),
                   controller == ControllerKind::kSeed
                       ? std::string("a tune history")
                       : fmt::format("a tune history of the {} controller", to_string(controller)));
  HistoryLog log;
  log.comments = std::move(csv.comments);
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    Evaluation e;
    e.gains.controller = controller;
    e.gains.structure = start.structure;
    if (!parse_evaluation_fields(csv.rows[r], 1, e) ||
        !parse_gains_fields(csv.rows[r], 1 + kEvaluationFieldCount, e.gains)) {
      throw std::runtime_error(
          fmt::format("{} line {}: a field is not a number", path, csv.lines[r]));
    }
    log.rows.push_back(e);
  }
  return log;
}

}  // namespace quadtune
