#pragma once
// Child processes of the vrths binary: the sweep's --isolate cases, bench's
// runs, render's ffmpeg. One fork/exec path, so a redirected log, dying with
// the parent, a trimmed environment and the wall time and peak memory of a
// child all work the same way everywhere. Here in apps/cli, beside its only
// users: the libraries below run nothing as a process. A signal's name
// (signalName) is controllers/loop/Interrupt.h's.

#include <sys/types.h>

#include <string>
#include <vector>

namespace vrths {

struct ProcessOptions {
    /// stdout and stderr go to this file (created or truncated); empty: inherited.
    std::string logFile;
    /// The child gets SIGKILL when the thread that started it ends (a
    /// killed sweep leaves no cases running).
    bool dieWithParent = false;
    /// Environment variables the child does not inherit.
    std::vector<std::string> unsetEnv;
    /// NAME=VALUE entries added to the child's environment.
    std::vector<std::string> addEnv;
};

struct ProcessExit {
    pid_t pid = -1;          ///< the child waited for; -1 when there was none to wait for
    int exitCode = -1;       ///< its exit status; -1 when a signal ended it
    int signal = 0;          ///< the signal that ended it; 0 when it exited
    double wallSeconds = 0;  ///< from startProcess to the end of the wait [s]
    long maxRssKb = 0;       ///< its peak resident memory [KiB]
    /// The shell's convention: the exit status, or 128 + signal; -1 when
    /// there was no child.
    int status() const { return signal ? 128 + signal : exitCode; }
};

/// Starts argv[0] (searched on PATH unless it contains a '/') with the
/// arguments argv[1..]. Throws std::runtime_error when it cannot be started
/// (fork fails, or the program cannot be executed).
pid_t startProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// Waits for the child `pid` (-1: any child) to end; retries when a signal
/// interrupts the wait. Returns pid -1 when there is no such child.
ProcessExit waitProcess(pid_t pid);

/// startProcess, then waitProcess.
ProcessExit runProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

}  // namespace vrths
