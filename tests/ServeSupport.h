#pragma once
// `vrths serve` and its peers as child processes for the link and OpenFresco
// tests (tests/test_link.cpp, tests/test_openfresco.cpp): each process's
// stdout and stderr in files, its end awaited for a bounded time (then
// SIGKILL and a failure), the port of serve's first line. Only executables
// that may run the binary (VRTHS_BINARY) include it.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <thread>

#include "SafetySupport.h"
#include "apps/cli/Process.h"

namespace vrths::test {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A vrths process with its stdout and stderr in files.
struct Child {
    pid_t pid = -1;
    std::string out, err;
};

/// Starts `vrths ARGS` (no core dumps), its output in base.out and base.err.
inline Child start(const std::string& args, const std::string& base) {
    Child c;
    c.out = base + ".out";
    c.err = base + ".err";
    c.pid = startProcess(
        {"/bin/sh", "-c",
         "ulimit -c 0; exec " + std::string(VRTHS_BINARY) + " " + args + " >" + c.out + " 2>" + c.err});
    return c;
}

/// Waits for the child to end, at most `limit` s (then SIGKILL and a failure); its exit status.
inline int finish(const Child& c, double limit = 120) {
    const auto t0 = Clock::now();
    int status = 0;
    while (::waitpid(c.pid, &status, WNOHANG) == 0) {
        if (secondsSince(t0) > limit) {
            ::kill(c.pid, SIGKILL);
            ::waitpid(c.pid, &status, 0);
            ADD_FAILURE() << "process " << c.pid << " did not end within " << limit << " s\n" << slurp(c.err);
            return -1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The port of a serve's first line, which must be exactly "listening on SCHEME://127.0.0.1:PORT".
inline int listeningPort(const Child& serve, const std::string& scheme = "udp") {
    const auto t0 = Clock::now();
    std::string text;
    while ((text = slurp(serve.out)).find('\n') == std::string::npos) {
        if (secondsSince(t0) > 60) {
            ADD_FAILURE() << "serve printed no line\n" << slurp(serve.err);
            return -1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const std::string line = text.substr(0, text.find('\n'));
    const std::string head = "listening on " + scheme + "://127.0.0.1:";
    EXPECT_EQ(line.rfind(head, 0), 0u) << line;
    const std::string port = line.substr(head.size());
    EXPECT_EQ(port.find_first_not_of("0123456789"), std::string::npos) << line;
    return std::stoi(port);
}

}  // namespace vrths::test
