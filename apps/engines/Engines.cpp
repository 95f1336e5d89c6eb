#include "Engines.h"

#include <chrono>
#include <string>

#include "EngineLoop.h"
#include "models/Text.h"

namespace vrths {

double secondsSince(EngineClock::time_point start) {
    return std::chrono::duration<double>(EngineClock::now() - start).count();
}

void takeLoopStatus(const SampledLoop& loop, EngineStats& stats) {
    if (const auto& stop = loop.stop()) {
        stats.status = stop->status;
        stats.message = stop->message;
    }
}

LoopColumns carColumns() {
    LoopColumns c;
    c.numbered = true;
    for (const char* body : {"carbody", "bogie_1", "bogie_2"}) {
        c.displacements.push_back(std::string("x_") + body);
        c.displacements.push_back(std::string("theta_") + body);
        c.accelerations.push_back(std::string("a_") + body);
        c.accelerations.push_back(std::string("alpha_") + body);
    }
    return c;
}

EngineStats runEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                      long lastSample) {
    if (engine.engine == "reference") return runReferenceEngine(engine, plant, loop, lastSample);
    if (engine.engine == "simbody") return runSimbodyEngine(engine, plant, loop, lastSample);
    throw ConfigError("engine", engine.engine, "expected simbody or reference");
}

}  // namespace vrths
