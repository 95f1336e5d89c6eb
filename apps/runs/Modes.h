#pragma once
// `vrths modes`: the configured specimen's modes with its wheel sets held
// fixed (models/Specimen.h; docs/MODEL.md sections 2 and 14.4), as data and
// as the JSON of `vrths modes --json FILE` (docs/OUTPUTS.md).

#include <vector>

#include "models/Config.h"
#include "models/Json.h"
#include "models/Specimen.h"

namespace vrths {

/// The modes of the specimen the configuration names (quarter or car);
/// ConfigError on key specimen for a bare table.
std::vector<SpecimenMode> specimenModesOf(const Config& cfg);
/// {"specimen", "coordinates", "modes": [{"frequency_hz", "damping_ratio",
/// "overdamped", "label", "shape"[, "published_frequency_hz"]}][, "source"]}:
/// the shapes in the coordinates z_carbody, ... or x_bogie, ...; the published
/// car's frequencies beside ours when every car.* key has its default.
JsonObject modesJson(const Config& cfg);

}  // namespace vrths
