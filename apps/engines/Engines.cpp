#include "Engines.h"

#include <string>

#include "models/Text.h"

namespace vrths {

EngineStats runEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                      long lastSample) {
    if (engine.engine == "reference") return runReferenceEngine(engine, plant, loop, lastSample);
    if (engine.engine == "simbody") return runSimbodyEngine(engine, plant, loop, lastSample);
    throw ConfigError("engine", engine.engine, "expected simbody or reference");
}

}  // namespace vrths
