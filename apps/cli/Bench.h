#pragma once
// `vrths bench [--json FILE]`: the performance cases of docs/PERFORMANCE.md.
#include "Cli.h"

namespace vrths {
int benchCommand(const CommandLine& cl, const std::string& jsonPath);
}
