#pragma once
// The run commands of vrths. Each validates its whole configuration before
// it writes anything, then writes config.ini, runs, and writes
// timeseries.csv and metrics.json (also when the run stops early).

#include "Cli.h"

namespace vrths {

/// Exit statuses of the run commands.
enum ExitStatus { kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitStopped = 3 };

/// The effective configuration as written to DIR/config.ini.
std::string configIni(const CommandLine& cl);
/// `vrths chirp`: chirp tracking test. Returns the exit status.
int runChirpCommand(const CommandLine& cl);
/// `vrths vbi`: vehicle-bridge RTHS (or the standard model). Returns the exit status.
int runVbiCommand(const CommandLine& cl);
/// `vrths design`: the designed controller as JSON on stdout.
int designCommand(const CommandLine& cl);
/// `vrths controllers`: the registry's names and descriptions.
int listControllersCommand(const CommandLine& cl);

}  // namespace vrths
