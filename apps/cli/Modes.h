#pragma once
// `vrths modes`: prints the specimen's modes (apps/runs/Modes.h) as a table,
// and with --json FILE writes them as JSON.

#include "Cli.h"

namespace vrths {

ExitStatus modesCommand(const CommandLine& cl);

}  // namespace vrths
