#pragma once
// The engines of the car on its tables (docs/MODEL.md section 14), behind
// runStandardEngine when the plant's specimen is the car: the loop is a
// MultiChannelController's of plant.tables channels, with carColumns().

#include "Engines.h"

namespace vrths {

EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample);

}  // namespace vrths
