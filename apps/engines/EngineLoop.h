#pragma once
// What every engine does around the sampled loop (the Simbody loop,
// SimbodyLoop.h, and the Eigen engines' FixedStepLoop.h): its wall clock,
// and the end of a run, where the loop's status becomes the engine's.

#include <chrono>

#include "Engines.h"

namespace vrths {

using EngineClock = std::chrono::steady_clock;

/// Seconds since `start` on the engines' clock.
double secondsSince(EngineClock::time_point start);

/// The run's status is the loop's: ok unless it stopped early.
void takeLoopStatus(const SampledLoop& loop, EngineStats& stats);

}  // namespace vrths
