// The quadtune subcommands. Each takes its arguments after the subcommand name and returns the
// process exit code; usage errors are thrown as UsageError.
#pragma once

#include <string>
#include <vector>

namespace quadtune {

struct CommandContext {
  std::vector<std::string> args;  // After the subcommand name.
  std::string command_line;       // The whole invocation, for file headers.
};

int run_simulate(const CommandContext& context);
int run_tune(const CommandContext& context);
int run_optbench(const CommandContext& context);
int run_sweep(const CommandContext& context);
int run_bench(const CommandContext& context);

}  // namespace quadtune
