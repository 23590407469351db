#include "intrudermd/base/stop_request.hpp"

#include <atomic>
#include <csignal>
#include <cstdint>
#include <ctime>

namespace imd {

namespace {

std::atomic<int> g_stop{0};
// When the request came, in CLOCK_MONOTONIC nanoseconds: clock_gettime is async-signal-safe, and
// a lock-free atomic is the only kind a handler may store to.
std::atomic<std::int64_t> g_stop_ns{0};
static_assert(std::atomic<std::int64_t>::is_always_lock_free);

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// The time goes first, so that whoever sees the flag sees the time of the request it belongs to.
void mark(int sig) {
  g_stop_ns.store(sig ? monotonic_ns() : 0);
  g_stop.store(sig);
}

extern "C" void on_stop_signal(int sig) { mark(sig); }

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

bool stop_requested() { return g_stop.load(std::memory_order_relaxed) != 0; }
int stop_signal() { return g_stop.load(); }
void request_stop(int signal) { mark(signal); }

double seconds_since_stop_request() {
  if (g_stop.load() == 0) return -1.0;
  return 1e-9 * static_cast<double>(monotonic_ns() - g_stop_ns.load());
}

}  // namespace imd
