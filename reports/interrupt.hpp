#pragma once
// Cooperative interruption by SIGINT/SIGTERM. The handler only records the signal; long loops
// call throw_if_interrupted() between units of work (a trim sweep, a linearization, a
// simulation), so a unit in flight is finished or discarded and files already written stay
// complete.

#include <stdexcept>

namespace heliwake::reports {

/// Thrown by throw_if_interrupted(); carries the signal number.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const noexcept { return signal_; }
  /// Conventional exit status 128 + signal.
  int exit_code() const noexcept { return 128 + signal_; }

 private:
  int signal_;
};

/// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_interrupt_handlers();
/// The signal received since installation (0 if none).
int interrupt_signal() noexcept;
/// Throws Interrupted if a signal was received.
void throw_if_interrupted();
/// Forgets a signal received (for an embedding process, such as the Python module, that keeps
/// running after an interrupted study).
void clear_interrupt() noexcept;

}  // namespace heliwake::reports
