#pragma once
// The run commands of vrths. Each validates its whole configuration before
// it writes anything, then writes config.ini, runs (streaming the rows to
// timeseries.csv.part), and writes timeseries.csv and metrics.json (also
// when the run stops early: an interlock, a numerical failure, SIGINT or
// SIGTERM). Every file appears complete or not at all (written under a
// .part name, then renamed).

#include "Cli.h"

#include <string>

namespace vrths {

/// Exit statuses of the run commands: 0 ok, 1 other error, 2 bad input,
/// 3 stopped early (an interlock tripped or the numerics failed; metrics.json
/// "status": "interlock"). An interrupted run (SIGINT, SIGTERM; "status":
/// "interrupted") exits with 128 + the signal number, as a shell reports a
/// process killed by that signal: 130 for SIGINT, 143 for SIGTERM.
enum ExitStatus { kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitStopped = 3 };
/// 0 for "ok", 3 for "interlock", 128 + the signal for "interrupted", 1 otherwise.
int exitStatusFor(const std::string& status);

/// The effective configuration as written to DIR/config.ini.
std::string configIni(const CommandLine& cl);
/// `vrths chirp`: chirp tracking test. Returns the exit status.
int runChirpCommand(const CommandLine& cl);
/// `vrths vbi`: vehicle-bridge RTHS (or the standard model). Returns the exit status.
int runVbiCommand(const CommandLine& cl);
/// `vrths robustness`: the chirp (or vbi) on perturbed plants, the
/// controller at its nominal design (Robustness.cpp). Returns the exit status.
int runRobustnessCommand(const CommandLine& cl);
/// `vrths design`: the designed controller as JSON on stdout.
int designCommand(const CommandLine& cl);
/// `vrths controllers`: the registry's names and descriptions.
int listControllersCommand(const CommandLine& cl);

}  // namespace vrths
