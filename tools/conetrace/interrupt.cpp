#include "tools/conetrace/interrupt.h"

#include <unistd.h>

#include <csignal>

#include "core/util/atomic_file.h"

namespace ct::cli {

namespace {

// Lock-free atomics are the only shared state a signal handler may touch.
std::atomic<bool> g_cancel{false};
std::atomic<bool> g_rendering{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

void on_signal(int sig) {
  int none = 0;
  const bool first = g_signal.compare_exchange_strong(none, sig);
  if (first && g_rendering.load()) {
    g_cancel.store(true);
    return;
  }
  remove_live_temporaries();
  constexpr char kMessage[] = "conetrace: interrupted\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  ::_exit(128 + sig);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void begin_cancellable_render() { g_rendering.store(true); }
void end_cancellable_render() { g_rendering.store(false); }
const std::atomic<bool>* render_cancel_flag() { return &g_cancel; }
int interrupting_signal() { return g_signal.load(); }

}  // namespace ct::cli
