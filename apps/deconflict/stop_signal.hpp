#pragma once
// SIGINT and SIGTERM while a long command (sweep) runs: the first asks it to stop (the flag it polls, e.g.
// eval::SweepControl::stop) and restores the default action, so that a second one ends the program at once.
#include <csignal>

#include <atomic>

namespace deconflict::app {

/// Installs the handlers for its lifetime (the previous ones are restored after), except for a signal the process
/// was started ignoring, which stays ignored. One at a time per process.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  /// Set once a signal arrived.
  const std::atomic<bool>* flag() const;
  /// The signal that arrived (SIGINT or SIGTERM), 0 if none.
  static int received();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace deconflict::app
