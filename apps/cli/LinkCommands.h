#pragma once
// The commands of a split run (docs/LINK.md): `vrths serve` (the transfer
// system waiting for its peer: a vrths substructure, or an OpenFresco
// client with --protocol openfresco) and `vrths vbi --link` (the numerical
// substructure against a served table). Each parses nothing itself, builds
// its case through the run API (every key checked before anything is
// bound, sent or written), prints the endpoint and one summary line, and
// returns the exit status.

#include "Cli.h"

namespace vrths {

/// `vrths serve --listen URL [--protocol vrths|openfresco]`.
ExitStatus serveCommand(const CommandLine& cl);
/// `vrths vbi --link URL`.
ExitStatus vbiLinkCommand(const CommandLine& cl);

}  // namespace vrths
