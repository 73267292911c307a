#include "python/command_call.h"

#include <signal.h>

#include <exception>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "apps/quadtune/commands.h"
#include "session/stop_signal.h"
#include "io/usage_error.h"

namespace py = pybind11;

namespace quadtune::python {

namespace {

// The dispositions of SIGINT and SIGTERM when the call began, put back when it ends: a command
// that stops on signals installs its own handlers (session/stop_signal.h) over Python's.
class SavedSignalHandlers {
 public:
  SavedSignalHandlers() {
    sigaction(SIGINT, nullptr, &interrupt_);
    sigaction(SIGTERM, nullptr, &terminate_);
  }
  ~SavedSignalHandlers() {
    sigaction(SIGINT, &interrupt_, nullptr);
    sigaction(SIGTERM, &terminate_, nullptr);
  }
  SavedSignalHandlers(const SavedSignalHandlers&) = delete;
  SavedSignalHandlers& operator=(const SavedSignalHandlers&) = delete;

 private:
  struct sigaction interrupt_ {};
  struct sigaction terminate_ {};
};

// Thrown through a command that cannot stop gracefully, to abandon it.
struct Abandoned {};

// One command at a time: the stop flag and the signal handlers belong to the process.
std::mutex g_command_mutex;
// Whether this thread is inside a command (its progress callable runs on it): a command called
// from there would wait for the mutex its own caller holds.
thread_local bool t_in_command = false;

}  // namespace

CommandCall call_command(const std::string& command, const std::vector<std::string>& args,
                         const py::object& progress) {
  if (t_in_command) {
    throw std::runtime_error(fmt::format(
        "quadtune {} was called from inside a running command's progress callable: commands run "
        "one at a time, and this one would wait for the command that called it; call it once "
        "that command has returned (Problem.evaluate may be called from there)",
        command));
  }
  CommandCall call;
  std::ostringstream out, err;
  CommandContext context;
  context.args = args;
  context.command_line = "quadtune " + command;
  for (const std::string& a : args) context.command_line += " " + a;
  context.out = &out;
  context.err = &err;
  // Runs with the GIL released; the callable and Python's pending signals need it back.
  context.progress = [&](const Progress& p) {
    py::gil_scoped_acquire gil;
    if (!call.callback_error.is_none()) return;  // Stopping already.
    try {
      if (!progress.is_none()) progress(p.done, p.total, p.best_cost);
      // A Ctrl-C that Python's handler caught (a command that installs no handlers of its own).
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      call.callback_error = e.value();
      if (stop_handlers_active()) {
        ::raise(SIGINT);  // Stops as the CLI's SIGINT does: the batch in flight, then the files.
      } else {
        throw Abandoned{};
      }
    }
  };

  enum class Failure { kNone, kUsage, kRunTime, kAbandoned };
  Failure failure = Failure::kNone;
  std::string message;
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(g_command_mutex);
    t_in_command = true;
    struct Leave {
      ~Leave() { t_in_command = false; }
    } leave;
    const SavedSignalHandlers saved;
    try {
      call.exit_code = run_command(command, context);
    } catch (const Abandoned&) {
      failure = Failure::kAbandoned;
    } catch (const UsageError& e) {
      failure = Failure::kUsage;
      message = one_line(e.what());
    } catch (const std::exception& e) {
      failure = Failure::kRunTime;
      message = one_line(e.what());
    } catch (...) {
      failure = Failure::kRunTime;
      message = "an unknown error";
    }
  }
  call.out = out.str();
  call.err = err.str();
  // A signal Python caught while the command ran, past its last progress call: for a command that
  // finished, its handler runs now and what it raises goes back with the output.
  if (failure == Failure::kNone && call.exit_code == 0 && PyErr_CheckSignals() != 0) {
    py::error_already_set interrupt;
    call.late_interrupt = interrupt.value();
  }
  switch (failure) {
    case Failure::kUsage:
      throw py::value_error(message);
    case Failure::kRunTime:
      throw std::runtime_error(message);  // RuntimeError in Python.
    case Failure::kAbandoned:
      call.exit_code = -1;
      break;
    case Failure::kNone:
      break;
  }
  return call;
}

}  // namespace quadtune::python
