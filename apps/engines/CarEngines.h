#pragma once
// The engines of the car on its tables (docs/MODEL.md section 14), behind
// runEngine and runStandardEngine when the plant's specimen is the car: the
// loop is a MultiChannelController's of plant.tables channels, with
// carColumns().
//   simbody:   SimbodyCarPlant (tables, car, Eq. 13 per table) / SimbodyCarStandardPlant
//   reference: CarStandardModel, fixed-step RK4 (the reference engine of
//     every specimen: ReferenceEngine.cpp; standard-sampled: SampledStandard.h)

#include "Engines.h"

namespace vrths {

EngineStats runSimbodyCarEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                long lastSample);
EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample);

}  // namespace vrths
