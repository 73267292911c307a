// SIGINT and SIGTERM as a request to stop: the handler only records the first signal, so the
// command finishes what it is writing (a second signal changes nothing) and exits 128 + signal.
#pragma once

namespace quadtune {

// Installs the handler for SIGINT and SIGTERM (with SA_RESTART, so that a write in progress is
// not cut short) and clears any earlier request.
void install_stop_handlers();
// The first signal received since install_stop_handlers(), or 0.
int stop_signal();
// Whether SIGINT is handled by install_stop_handlers()'s handler now (an in-process caller that
// saved and restores its own handlers asks it to tell a stoppable command from the others).
bool stop_handlers_active();
// "SIGINT", "SIGTERM", or "signal N".
const char* signal_name(int signal);

}  // namespace quadtune
