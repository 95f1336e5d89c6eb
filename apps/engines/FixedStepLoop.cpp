#include "FixedStepLoop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/Text.h"

namespace vrths {

EngineStats runFixedStepLoop(FixedStepPlant& plant, const std::string& engine, double Ts, long substeps,
                             SampledLoop& loop, long lastSample, EngineClock::time_point start) {
    EngineStats stats;
    stats.engine = engine;
    loop.reserveRows(lastSample + 1);
    PlantSample s;  // one sample's storage, reused
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            const double t = double(k) * Ts;
            plant.sample(k, t, loop.commands(), s);
            loop.onSample(k, s);
            if (loop.stopRequested()) break;
            if (!plant.finite()) {
                loop.engineFailure(t, "numerical.non_finite", "state not finite");
                break;
            }
            if (k == lastSample) break;
            stats.clampedEvaluations += plant.advance(t, Ts, substeps, loop.commands());
            stats.steps += substeps;
        }
    } catch (const std::exception& e) {
        loop.engineFailure(double(k) * Ts, "numerical.integrator", oneLine(e.what()));
    }
    loop.flushStream();  // the streamed rows are part of the run's cost
    stats.realizations = 4 * stats.steps;
    stats.simulatedTime = double(std::max(0L, std::min(k, lastSample))) * Ts;
    takeLoopStatus(loop, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

bool allFinite(const double* x, size_t n) {
    return std::all_of(x, x + n, [](double v) { return std::isfinite(v); });
}

}  // namespace vrths
