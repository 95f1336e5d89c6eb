#include "EngineLoop.h"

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

}  // namespace vrths
