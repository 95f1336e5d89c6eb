#pragma once
// The one rule for the names a registration or a controller brings into a
// run: registered controller names, parameter keys, tunables, choices and
// the signals a controller or a reference source records as time-series
// columns (controllers/loop/SampledLoop.h checkSignalNames). A name is
// 1..kMaxRegisteredName (64) characters of A-Z a-z 0-9 _ - not starting
// with '-', and, when dotted, words of those joined by single '.': it can
// be written in INI (`key = value`: no '#', '=', '[' or space), as
// `--key` on the command line and as a CSV column (no ',', quote or line
// break).

#include <string>

namespace vrths {

/// True when `name` follows the rule above (dotted: '.' between words allowed).
bool isRegisteredName(const std::string& name, bool dotted);

}  // namespace vrths
