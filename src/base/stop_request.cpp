#include "intrudermd/base/stop_request.hpp"

#include <atomic>
#include <csignal>

namespace imd {

namespace {

std::atomic<int> g_stop{0};

extern "C" void on_stop_signal(int sig) { g_stop.store(sig); }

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
void request_stop(int signal) { g_stop.store(signal); }

}  // namespace imd
