#pragma once
/// @file
/// Ctrl-C and SIGTERM as a request to stop, not a kill: the handler only records the signal, and the
/// long loops (a run's ticks, a study's runs) poll it and throw Interrupted, so the stack unwinds and
/// every staged output directory removes itself (docs/conventions.md: nothing partial is left).

#include <stdexcept>

namespace wb {

/// Thrown by check_interrupt() once a SIGINT or SIGTERM has arrived.
class Interrupted : public std::runtime_error {
 public:
  /// The signal that asked to stop.
  explicit Interrupted(int signal);
  /// SIGINT or SIGTERM.
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Routes SIGINT and SIGTERM to the request flag (call once, from main).
void install_interrupt_handlers();
/// The signal that asked to stop, 0 if none has.
int interrupt_signal();
/// Throws Interrupted if a stop was requested; cheap enough for every tick (one relaxed atomic load).
void check_interrupt();
/// Records a stop request as the handler does (tests use it in place of a signal).
void request_interrupt(int signal);
/// Forgets a stop request (tests).
void clear_interrupt();

}  // namespace wb
