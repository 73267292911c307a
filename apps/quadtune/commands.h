// The quadtune subcommands. Each takes its arguments after the subcommand name and its output
// streams, and returns the process exit code; usage errors are thrown as UsageError, failures at
// run time as other exceptions. The `quadtune` binary and the Python module call the same
// functions, so that they cannot disagree.
#pragma once

#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace quadtune {

// How far a long command has got: evaluations (tune) or points (sweep) done of those planned,
// and the lowest cost so far (NaN where the command has none yet).
struct Progress {
  long done = 0;
  long total = 0;
  double best_cost = 0.0;
};

struct CommandContext {
  std::vector<std::string> args;   // After the subcommand name.
  std::string command_line;        // The whole invocation, for file headers.
  std::ostream* out = &std::cout;  // Tables, JSON and the end-of-run report.
  std::ostream* err = &std::cerr;  // Notes and messages beside them.
  // Called from the calling thread after each batch of tune and sweep. When empty, a progress line
  // goes to stderr if it is a terminal.
  std::function<void(const Progress&)> progress;

  // Whether to draw the progress line on the terminal: no callback, and `err` is a terminal.
  bool shows_progress_line() const;
};

// `quadtune NAME ...`, one function per command (NAME_command; the library's own entries, such as
// tuner/tune.h's run_tune, keep their names).
int simulate_command(const CommandContext& context);
int tune_command(const CommandContext& context);
int pareto_command(const CommandContext& context);
int optbench_command(const CommandContext& context);
int sweep_command(const CommandContext& context);
int bench_command(const CommandContext& context);
int export_command(const CommandContext& context);
int identify_command(const CommandContext& context);
int report_command(const CommandContext& context);

// The command called `name`; throws UsageError naming the commands for any other name.
int run_command(const std::string& name, const CommandContext& context);

}  // namespace quadtune
