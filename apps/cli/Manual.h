#pragma once
// What outside tools read of the vrths binary, generated from its command
// table (Commands.cpp) and the key registry, so they list exactly what the
// parser accepts: the bash completion script (`vrths completion`) and the
// man page vrths.1 (`vrths man`). The build writes both into the build tree
// and `cmake --install` installs them (share/bash-completion/completions/vrths,
// share/man/man1/vrths.1).

#include <string>

namespace vrths {

/// A bash script defining `_vrths` and `complete -F _vrths vrths`: the
/// commands (the first word), each command's options and keys, the values
/// of the options that take a closed list (controllers, choice keys).
std::string bashCompletion();

/// The man page in roff (man(7)): the commands with their options, every
/// key with its unit, choices and default, the exit statuses.
std::string manPage();

/// `vrths man`: on a terminal the page formatted by `man -l -` (when man(1)
/// is there), else its roff on stdout (`vrths man > vrths.1`). Returns the
/// exit status.
int showManPage();

}  // namespace vrths
