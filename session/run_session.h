// The opening of a long run in its folder, one sequence for tune and pareto alike: the folder
// made and locked, a run there refused unless --overwrite or --resume, a killed run's temporaries
// cleared, the outputs an earlier run left removed, the log read back and checked against the
// options on --resume, config.ini written, and the log opened to grow by whole rows.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "session/run_folder.h"
#include "session/run_lock.h"
#include "io/tune_outputs.h"
#include "io/usage_error.h"

namespace quadtune {

// Where a run stands when its files are written; summary.json's "status".
enum class RunState { kRunning, kInterrupted, kComplete };
const char* to_string(RunState state);

struct RunFolderSpec {
  std::string command;                    // "tune", "pareto": named in every message.
  std::string out;                        // The folder.
  bool resuming = false;                  // --resume: the folder's run goes on.
  bool overwrite = false;                 // --overwrite: a new run may replace one there.
  std::vector<std::string> output_files;  // Every file the run writes there.
  // Removed when a new run starts, so that an earlier run's results never pass for this one's.
  std::vector<std::string> results;
  std::string log_file;                 // The log that grows by rows (history.csv, all.csv).
  std::string log_noun;                 // What the resume line calls it ("its history").
  std::string config;                   // config.ini's body.
  std::string config_title;             // config.ini's first line, a comment.
  std::vector<std::string> log_header;  // The log's comment lines (checked on --resume).
};

// A log's comment lines: `title`, the revision, and a "config KEY = VALUE" line per line of
// `config`, so that a resume can refuse a log written with other options.
std::vector<std::string> run_log_header(const std::string& title, const std::string& config);

class RunSession {
 public:
  // Makes and locks the folder; refuses to replace a run there (a new run without --overwrite);
  // clears a killed run's temporaries and, for a new run, the results an earlier run left.
  // Throws UsageError or std::runtime_error as run_folder.h and run_lock.h say.
  RunSession(RunFolderSpec spec, std::ostream& err);

  // On --resume, the log in the folder read by `read(path)` (a struct with `comments` and
  // `rows`), its options checked against the spec's header; an empty log otherwise, or when there
  // is none. A log that cannot be read, or was written with other options, throws
  // std::runtime_error saying how to start the run afresh.
  template <typename Log, typename Read>
  Log read_log(Read read) const {
    Log log;
    if (!spec_.resuming || !std::filesystem::exists(path(spec_.log_file))) return log;
    try {
      log = read(path(spec_.log_file));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("cannot resume {}: {}; {}", quote(spec_.out), e.what(),
                                           start_afresh_advice(spec_.command, spec_.out)));
    }
    check_logged_options(log.comments, spec_.log_header, spec_.out, spec_.log_file, spec_.command);
    return log;
  }

  // On --resume with `rows` rows logged: true, after a note on `err`, when the folder already
  // holds the complete run (and every file of `also_needed`): nothing to do. Otherwise notes the
  // resume and returns false; a new run returns false at once.
  bool holds_complete_run_already(long rows, const std::vector<std::string>& also_needed) const;

  // Writes config.ini and opens the log: new with the spec's header and `header_row`, or, with
  // `rows` rows replayed, continued after them; either checkpointed once, so that it exists.
  HistoryWriter open_log(long rows, const std::string& header_row) const;

  // "OUT/" + file.
  std::string path(const std::string& file) const { return spec_.out + "/" + file; }
  const RunFolderSpec& spec() const { return spec_; }

 private:
  RunFolderSpec spec_;
  std::ostream& err_;
  std::optional<RunLock> lock_;
};

}  // namespace quadtune
