// The Simbody engine: the multibody plants under the Simbody sampled loop.
#include <Simbody.h>

#include <memory>
#include <stdexcept>

#include "Engines.h"
#include "SimbodyLoop.h"
#include "SimbodyPlant.h"
#include "models/Text.h"

namespace vrths {

namespace {

std::unique_ptr<SimTK::Integrator> makeIntegrator(const std::string& name, const SimTK::System& sys) {
    if (name == "rk-merson") return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
    if (name == "rk3") return std::make_unique<SimTK::RungeKutta3Integrator>(sys);
    if (name == "rk2") return std::make_unique<SimTK::RungeKutta2Integrator>(sys);
    if (name == "cpodes") return std::make_unique<SimTK::CPodesIntegrator>(sys);
    throw ConfigError("simbody.integrator", name, "unknown integrator");
}

}  // namespace

EngineStats runSimbodyLoop(SimTK::MultibodySystem& system, const std::function<SimTK::State()>& makeState,
                           const EngineParams& engine, SampledLoop& loop, long lastSample,
                           SimbodySampledLoopHandler::Sense sense, SimbodySampledLoopHandler::Hold hold,
                           EngineClock::time_point start) {
    EngineStats stats;
    stats.engine = "simbody";
    const double Ts = engine.samplePeriod();
    loop.reserveRows(lastSample + 1);
    auto* handler =
        new SimbodySampledLoopHandler(system, Ts, lastSample, loop, std::move(sense), std::move(hold));
    system.addEventHandler(handler);  // the system owns it
    SimTK::State state = makeState();
    std::unique_ptr<SimTK::Integrator> integ = makeIntegrator(engine.integrator, system);
    integ->setAccuracy(engine.accuracy);
    integ->setMaximumStepSize(Ts);
    SimTK::TimeStepper stepper(system, *integ);
    try {
        stepper.initialize(state);
        // The handler terminates the run after the last sample (or when the
        // loop asks to stop); half a period of slack keeps the final event
        // inside the interval.
        stepper.stepTo((double(lastSample) + 0.5) * Ts);
        if (handler->lastHandledSample() < lastSample && !loop.stopRequested())
            throw std::runtime_error("Simbody stopped before the last sample");
    } catch (const std::exception& e) {
        loop.engineFailure(integ->getTime(), "numerical.integrator", oneLine(e.what()));
    }
    loop.flushStream();  // the streamed rows are part of the run's cost
    stats.steps = integ->getNumStepsTaken();
    stats.realizations = integ->getNumRealizations();
    stats.simulatedTime = double(std::max(0L, handler->lastHandledSample())) * Ts;
    takeLoopStatus(loop, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runSimbodyEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                             long lastSample) {
    const auto start = EngineClock::now();
    SimbodyPlant model(plant);
    EngineStats stats = runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [&model](SimTK::State& s, const std::vector<double>& u) { model.setCommands(s, u); }, start);
    stats.clampedEvaluations = model.clampedEvaluations();
    return stats;
}

}  // namespace vrths
