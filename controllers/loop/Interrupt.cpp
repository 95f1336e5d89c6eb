#include "Interrupt.h"

#include <atomic>
#include <csignal>
#include <cstdio>

namespace vrths {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the stop flag must be usable in a signal handler");

extern "C" void onInterruptSignal(int signo) { g_signal.store(signo, std::memory_order_relaxed); }

}  // namespace

void installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = onInterruptSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;  // a second signal takes the default action
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

int interruptSignal() { return g_signal.load(std::memory_order_relaxed); }

void requestInterrupt(int signo) { g_signal.store(signo, std::memory_order_relaxed); }

void clearInterrupt() { g_signal.store(0, std::memory_order_relaxed); }

const char* interruptSignalName(int signo) {
    if (signo == SIGINT) return "SIGINT";
    if (signo == SIGTERM) return "SIGTERM";
    thread_local char buf[32];  // runs on several threads may name their stop at once
    std::snprintf(buf, sizeof buf, "signal %d", signo);
    return buf;
}

}  // namespace vrths
