#pragma once
// What every engine does around the sampled loop (Engines.cpp,
// CarEngines.cpp, SampledStandard.cpp): its wall clock, and the end of a
// run, where the loop's status and the counts become the engine's.

#include <chrono>

#include "Engines.h"

namespace vrths {

using EngineClock = std::chrono::steady_clock;

/// Seconds since `start` on the engines' clock.
double secondsSince(EngineClock::time_point start);

/// The run's status is the loop's: ok unless it stopped early.
void takeLoopStatus(const SampledLoop& loop, EngineStats& stats);

/// The end of a fixed-step RK4 run stopped at sample k: the streamed rows
/// flushed (they are part of the run's cost), 4 realizations per step, the
/// simulated time up to the last sample integrated (k, at most lastSample)
/// and the loop's status.
void finishFixedStepRun(SampledLoop& loop, long k, long lastSample, double Ts, EngineStats& stats);

}  // namespace vrths
