// The output folder of a long run (tune, pareto): created and checked before any work, never
// silently replaced, cleared of a killed run's temporaries, and the --resume arguments that re-read
// the run's own config.ini. Every message names the command, so each reads as its own.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "io/option_parsing.h"

namespace quadtune {

// Creates the output folder and makes sure files can be written in it: a usage error before any
// work, not a failure after the first checkpoint.
void prepare_output_folder(const std::string& out);

// Before any work, for a command that writes one file (`option` = `path`: simulate --trace,
// sweep --out, export --out, pareto --pick --out, identify --out). A UsageError for an empty name,
// a folder, or a file that exists unless `overwrite`, so that nothing is replaced by accident (a
// trace over a run's best_gains.ini); a device or a FIFO (/dev/null) is written in place and not
// refused (core/atomic_file.h). A std::runtime_error when a run holds the folder's lock
// (refuse_a_folder_in_use, which the command calls again before it writes).
void check_output_file(const std::string& option, const std::string& path, bool overwrite);

// A new run in a folder that holds one of `files` would replace it: only with `overwrite`, so
// that nothing computed is lost by accident. Throws UsageError naming the folder and the way out
// (`quadtune COMMAND --resume`).
void refuse_to_replace_a_run(const std::string& out, bool overwrite,
                             const std::vector<std::string>& files, const std::string& command);

// Temporary files that a killed run left beside `files` (core/atomic_file.h names them
// "<file>.tmp-<pid>").
void remove_stale_temporaries(const std::string& dir, const std::vector<std::string>& files);

// For --resume DIR: checks DIR (a folder with a config.ini, else UsageError naming it) and
// returns the arguments that re-read the run: --config DIR/config.ini --out DIR, plus the options
// of `kept` that were given (--threads and the hidden test options). Any other given option is a
// UsageError.
std::vector<std::string> resume_arguments(const po::variables_map& vm,
                                          const std::vector<std::string>& kept,
                                          const std::string& command);

// What to do with a run in `out` that cannot be resumed: "start it afresh, replacing its files:
// quadtune COMMAND --config 'OUT/config.ini' --out 'OUT' --overwrite", a command that then runs
// (a new run into the folder needs --overwrite).
std::string start_afresh_advice(const std::string& command, const std::string& out);

// Throws std::runtime_error ("cannot resume OUT: FILE was written with other options ...; start it
// afresh ...") unless the "config ..." lines of a log's comments are those of `header`, the
// comment lines the run now writes.
void check_logged_options(const std::vector<std::string>& logged_comments,
                          const std::vector<std::string>& header, const std::string& out,
                          const std::string& file, const std::string& command);

// "# plant-file /abs/plant.ini holds fnv1a-64 0123456789abcdef\n" for each input file the
// options of `vm` name (--plant-file, --model-file, --gains other than 'published'; by then
// absolute paths, flight_options()): config.ini's record of what the run read. As comment lines
// they leave the options as they were, and in a log's header they make a resume refuse a file
// that changed since the run began (check_logged_options) instead of flying other data.
std::string input_file_digests(const po::variables_map& vm);

// Whether DIR/summary.json says "complete" with `evaluations` evaluations.
bool holds_complete_run(const std::string& dir, long evaluations);

// After a run: the note on stderr for a SIGINT or SIGTERM received (the run stopped early with
// every file complete, or it had finished), and the exit code, 128 + signal; 0 without a signal.
int report_stop_signal(std::ostream& err, const std::string& command, bool complete,
                       long evaluations, const std::string& out);

// The whole file, or "" if it cannot be read.
std::string read_text(const std::string& path);
// The lines of `text` without their '\n'.
std::vector<std::string> lines_of(const std::string& text);
// The number after "key": in a summary.json, or -1.
long summary_number(const std::string& json, const std::string& key);
// The first line where `a` and `b` differ, "'x' against 'y'"; "" when they are equal.
std::string first_difference(const std::vector<std::string>& a, const std::vector<std::string>& b);

}  // namespace quadtune
