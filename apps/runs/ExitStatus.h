#pragma once
// Exit statuses of vrths's commands and of the runs behind them, and the one
// mapping of an exception to an exit status and its one-line message: the
// binary's main(), a sweep's in-process cases and the study's runs all end
// through it, so each failure reads and exits the same way everywhere.
//
//   0    ok
//   1    any other error (a write that failed, an engine that threw, ...)
//   2    bad input (a ConfigError: the message names the key and the value)
//   3    stopped early: an interlock tripped or the numerics failed
//   128 + N  interrupted by signal N (SIGINT 130, SIGTERM 143), or a child
//        process ended by it (a sweep's crashed --isolate case: 139 for SIGSEGV)

#include <exception>
#include <string>

#include "models/RunStatus.h"

namespace vrths {

/// An exit status: one of the named values or 128 + a signal number.
enum ExitStatus : int { kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitStopped = 3 };

/// The exit status of a run's status: 0 for ok, 3 for interlock, 128 + the
/// stop request's signal for interrupted (SIGINT when none is pending), 2
/// for bad-input, 1 otherwise.
ExitStatus exitStatusFor(RunStatus status);

/// The exit status of a number read back (a sweep.json's exit_code, a child's
/// status): itself when it is an integer 0..255, else 1 (an error).
ExitStatus exitStatusOf(double code);

/// How a command ends on an exception: its exit status and the one line
/// it prints on stderr.
struct Failure {
    ExitStatus status = kExitError;
    std::string message;
};

/// A ConfigError is bad input, "vrths: <what>" (exit 2); any other exception
/// "vrths: error: <what>" (exit 1). The text is clipped to one printable
/// line (oneLine, models/Text.h): messages may quote input.
Failure failureOf(const std::exception& e);

}  // namespace vrths
