#include "core/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <string>

namespace wb {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

extern "C" void on_signal(int signal) { g_signal.store(signal, std::memory_order_relaxed); }

std::string signal_text(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

}  // namespace

Interrupted::Interrupted(int signal) : std::runtime_error("interrupted by " + signal_text(signal)), signal_(signal) {}

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int interrupt_signal() { return g_signal.load(std::memory_order_relaxed); }

void check_interrupt() {
  if (const int signal = interrupt_signal()) throw Interrupted(signal);
}

void request_interrupt(int signal) { on_signal(signal); }

void clear_interrupt() { g_signal.store(0, std::memory_order_relaxed); }

}  // namespace wb
