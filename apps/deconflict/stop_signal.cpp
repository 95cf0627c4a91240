#include "stop_signal.hpp"

namespace deconflict::app {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

void onStopSignal(int signal) {
  g_signal = signal;
  g_stop.store(true, std::memory_order_relaxed);
}

// A signal the process was started ignoring stays ignored (POSIX's rule for interactive signals: a shell without
// job control starts background commands with SIGINT ignored, so that Ctrl-C on the script leaves them running).
void catchUnlessIgnored(int signal, struct sigaction* old) {
  sigaction(signal, nullptr, old);
  if (old->sa_handler == SIG_IGN) return;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  sigaction(signal, &sa, nullptr);
}

}  // namespace

StopOnSignal::StopOnSignal() {
  catchUnlessIgnored(SIGINT, &old_int_);
  catchUnlessIgnored(SIGTERM, &old_term_);
}

StopOnSignal::~StopOnSignal() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>* StopOnSignal::flag() const { return &g_stop; }

int StopOnSignal::received() { return g_signal; }

}  // namespace deconflict::app
