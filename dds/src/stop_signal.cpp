#include "platoon/dds/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace platoon::dds {
namespace {
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int signal_number) {
  g_stop_signal.store(signal_number);
}
}  // namespace

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() {
  return g_stop_signal.load();
}

}  // namespace platoon::dds
