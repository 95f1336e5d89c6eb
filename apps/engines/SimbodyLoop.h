#pragma once
// The Simbody sampled-loop run shared by every Simbody plant (SimbodyEngine.cpp,
// StandardEngines.cpp): the handler samples at k*Ts, the TimeStepper integrates
// between. makeState builds the initial state; it is called after the
// handler has been added, since adding it changes the system's topology.

#include <Simbody.h>

#include <functional>

#include "EngineLoop.h"
#include "controllers/loop/SimbodySampledLoopHandler.h"

namespace vrths {

/// Runs samples 0..lastSample of `loop` on `system`; stats.engine =
/// "simbody", its wall time from `start` (the plant's construction counts).
EngineStats runSimbodyLoop(SimTK::MultibodySystem& system, const std::function<SimTK::State()>& makeState,
                           const EngineParams& engine, SampledLoop& loop, long lastSample,
                           SimbodySampledLoopHandler::Sense sense, SimbodySampledLoopHandler::Hold hold,
                           EngineClock::time_point start);

}  // namespace vrths
