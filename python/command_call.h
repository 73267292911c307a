// A quadtune command run in-process for Python: the argument vector the CLI would parse, the same
// command function, its output captured, its progress passed to a Python callable. Signals behave
// as in the CLI (a SIGINT stops a tune after the batch in flight with every file complete), and
// Python's own handlers are back in place when the call returns.
#pragma once

#include <string>
#include <vector>

#include <pybind11/pybind11.h>

namespace quadtune::python {

struct CommandCall {
  int exit_code = 0;
  std::string out;  // What the command printed on stdout.
  std::string err;  // On stderr.
  // The exception the progress callable raised (KeyboardInterrupt included), or None. A tune
  // stops on it as on SIGINT and writes its files; any other command is abandoned.
  pybind11::object callback_error = pybind11::none();
  // A KeyboardInterrupt (or what Python's SIGINT handler raised) for a Ctrl-C that came after the
  // command had finished, exit 0 and its files written; None otherwise. Taken here, so that it
  // does not strike after the call and take the command's output with it.
  pybind11::object late_interrupt = pybind11::none();
};

// Runs `command` with `args` (without the program and command names) with the GIL released,
// calling `progress(done, total, best_cost)` with the GIL held after each batch. Throws
// pybind11::value_error with the CLI's message for a usage error (exit 2 in the CLI) and
// std::runtime_error (RuntimeError in Python) for a failure at run time (exit 1).
CommandCall call_command(const std::string& command, const std::vector<std::string>& args,
                         const pybind11::object& progress);

}  // namespace quadtune::python
