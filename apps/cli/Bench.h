#pragma once
// `vrths bench [--json FILE]`: the performance cases of issue 6.
#include "Cli.h"

namespace vrths {
int benchCommand(const CommandLine& cl, const std::string& jsonPath);
}
