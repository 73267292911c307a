#include "session/run_session.h"

#include <system_error>

#include <fmt/ostream.h>

#include "core/atomic_file.h"
#include "core/build_info.h"

namespace quadtune {

const char* to_string(RunState state) {
  switch (state) {
    case RunState::kRunning:
      return "running";
    case RunState::kInterrupted:
      return "interrupted";
    case RunState::kComplete:
      return "complete";
  }
  return "running";
}

std::vector<std::string> run_log_header(const std::string& title, const std::string& config) {
  std::vector<std::string> header = {title, fmt::format("revision {}", kGitRevision)};
  for (const std::string& line : lines_of(config)) header.push_back("config " + line);
  return header;
}

RunSession::RunSession(RunFolderSpec spec, std::ostream& err) : spec_(std::move(spec)), err_(err) {
  prepare_output_folder(spec_.out);
  // Before anything is read or written there: a run still writing the folder refuses this one.
  lock_.emplace(folder_lock_path(spec_.out), spec_.out, spec_.command, err_);
  if (!spec_.resuming) {
    refuse_to_replace_a_run(spec_.out, spec_.overwrite, spec_.output_files, spec_.command);
  }
  remove_stale_temporaries(spec_.out, spec_.output_files);
  if (!spec_.resuming) {
    std::error_code ec;
    for (const std::string& file : spec_.results) std::filesystem::remove(path(file), ec);
  }
}

bool RunSession::holds_complete_run_already(long rows,
                                            const std::vector<std::string>& also_needed) const {
  if (!spec_.resuming) return false;
  bool complete = holds_complete_run(spec_.out, rows);
  for (const std::string& file : also_needed) {
    complete = complete && std::filesystem::exists(path(file));
  }
  if (complete) {
    fmt::print(err_, "quadtune {}: {} holds a complete run ({} evaluations): nothing to resume\n",
               spec_.command, spec_.out, rows);
    return true;
  }
  fmt::print(err_, "quadtune {}: resuming {} from {} evaluations in {}\n", spec_.command, spec_.out,
             rows, spec_.log_noun);
  return false;
}

HistoryWriter RunSession::open_log(long rows, const std::string& header_row) const {
  write_file_atomically(path("config.ini"), spec_.config_title + "\n" + spec_.config);
  HistoryWriter log = rows == 0 ? HistoryWriter(path(spec_.log_file), spec_.log_header, header_row)
                                : HistoryWriter::continuing(path(spec_.log_file), rows);
  log.checkpoint();  // A new log exists from the start, rows or not.
  return log;
}

}  // namespace quadtune
