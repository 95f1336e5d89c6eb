#pragma once
// The one declaration of every parameter a program of vrths knows: the
// built-in keys (models/), the controllers' (their registry), the bridge's
// and the vehicle-bridge run's (bridge/), the sweep's (sweep.save) and the
// identification test's (excite.*). The CLI, the Python module, the study
// reader and the tests call it before they read a configuration, so that
// every key of `vrths config` is a key of each of them (and config.ini is
// the same from each). A plug-in's keys come with the plug-in (loadPlugin).

#include <string>
#include <vector>

#include "models/Config.h"

namespace vrths {

/// Declares every built-in parameter into the process-wide registry
/// (models/Config.h). Idempotent and cheap after the first call.
void declareAllParameters();

/// A key that `cfg` never reads, whatever its value: setting it changes
/// nothing, because of the value of `because`.
struct UnreadKey {
    std::string key;      ///< e.g. "tables"
    std::string because;  ///< the key that makes it unread, e.g. "specimen"
    std::string why;      ///< e.g. "only specimen = car reads car.* and tables"
};

/// The keys of `cfg` that its other keys leave unread (docs/PARAMETERS.md,
/// "Bad input"): car.* and tables unless specimen = car; realtime.priority
/// and realtime.overrun unless realtime = on (or link.mode = realtime,
/// which turns it on for the table's side); load.force unless load =
/// moving-force without the car (the car's moving loads are its axle
/// weights). The CLI refuses such a key given on its command line and warns
/// about one a --config file sets away from its default (a run's config.ini
/// carries every key, at its defaults where the run did not read it).
std::vector<UnreadKey> unreadKeys(const Config& cfg);

}  // namespace vrths
