#pragma once
// What every engine does around the sampled loop (the Simbody loop,
// SimbodyLoop.h, and the Eigen engines' FixedStepLoop.h): its wall clock,
// and the end of a run, where the loop's status becomes the engine's.

#include <chrono>

#include "Engines.h"

namespace vrths {

using EngineClock = std::chrono::steady_clock;

/// Seconds since `start` on the engines' clock.
inline double secondsSince(EngineClock::time_point start) {
    return std::chrono::duration<double>(EngineClock::now() - start).count();
}

/// The run's status is the loop's: ok unless it stopped early.
inline void takeLoopStatus(const SampledLoop& loop, EngineStats& stats) {
    if (const auto& stop = loop.stop()) {
        stats.status = stop->status;
        stats.message = stop->message;
    }
}

}  // namespace vrths
