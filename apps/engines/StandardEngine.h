#pragma once
// The standard model's run on either engine, the same for the quarter
// vehicle and the car: the bridge discretized at T_s, then the Eigen model
// (a FixedStepPlant, RK4 substeps for the bridge's highest mode) under
// runFixedStepLoop, or the Simbody model under runSimbodyLoop. The two
// models stay two implementations; only this choice is shared.

#include "FixedStepLoop.h"
#include "SimbodyLoop.h"

namespace vrths {

/// EigenModel(bridge, vbi, irregularity, plant), a FixedStepPlant;
/// SimbodyModel(plant, bridge, vbi, irregularity) with updSystem(),
/// makeInitialState() and sample(state). The loop's commands are ignored.
template <class EigenModel, class SimbodyModel>
EngineStats runStandardModel(const EngineParams& engine, const PlantParams& plant,
                             const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    const double Ts = engine.samplePeriod();
    const ModalBridge bridge(setup.bridge, Ts);
    const TrackIrregularity irregularity(setup.irregularity);
    if (engine.engine != "simbody") {
        EigenModel model(bridge, setup.vbi, irregularity, plant);
        return runFixedStepLoop(model, engine.engine, Ts, bridgeSubsteps(bridge, engine), loop, lastSample,
                                start);
    }
    EngineStats stats;
    stats.engine = engine.engine;
    SimbodyModel model(plant, bridge, setup.vbi, irregularity);
    runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [](SimTK::State&, const std::vector<double>&) {}, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

}  // namespace vrths
