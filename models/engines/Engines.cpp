#include "Engines.h"

#include "SimbodyPlant.h"
#include "controllers/SimbodySampledLoopHandler.h"
#include "models/ReferenceModel.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace vrths {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::unique_ptr<SimTK::Integrator> makeIntegrator(const std::string& name, const SimTK::System& sys) {
    if (name == "rk-merson") return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
    if (name == "rk3") return std::make_unique<SimTK::RungeKutta3Integrator>(sys);
    if (name == "rk2") return std::make_unique<SimTK::RungeKutta2Integrator>(sys);
    if (name == "cpodes") return std::make_unique<SimTK::CPodesIntegrator>(sys);
    throw ConfigError("simbody.integrator", name, "unknown integrator");
}

}  // namespace

EngineStats runEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                      long lastSample) {
    if (engine.engine == "reference") return runReferenceEngine(engine, plant, loop, lastSample);
    if (engine.engine == "simbody") return runSimbodyEngine(engine, plant, loop, lastSample);
    throw ConfigError("engine", engine.engine, "expected simbody or reference");
}

EngineStats runSimbodyEngine(const EngineParams& engine, const PlantParams& plant,
                             SampledLoop& loop, long lastSample) {
    const auto start = Clock::now();
    EngineStats stats;
    stats.engine = "simbody";
    const double Ts = engine.samplePeriod();

    SimbodyPlant model(plant);
    const HydraulicActuator& actuator = model.getActuator();
    auto* handler = new SimbodySampledLoopHandler(
        model.getSystem(), Ts, lastSample, loop,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [&actuator](SimTK::State& s, double u) { actuator.setCommand(s, u); });
    model.updSystem().addEventHandler(handler);  // the system owns it

    SimTK::State state = model.makeInitialState();
    std::unique_ptr<SimTK::Integrator> integ = makeIntegrator(engine.integrator, model.getSystem());
    integ->setAccuracy(engine.accuracy);
    integ->setMaximumStepSize(Ts);
    SimTK::TimeStepper stepper(model.getSystem(), *integ);
    try {
        stepper.initialize(state);
        // The handler terminates the run after the last sample; half a period
        // of slack keeps the final event inside the interval.
        stepper.stepTo((double(lastSample) + 0.5) * Ts);
        if (handler->lastHandledSample() < lastSample)
            throw std::runtime_error("Simbody stopped at t = " + std::to_string(integ->getTime()) +
                                     " s before the last sample");
    } catch (const std::exception& e) {
        stats.status = "failed";
        stats.message = e.what();
    }
    stats.steps = integ->getNumStepsTaken();
    stats.realizations = integ->getNumRealizations();
    stats.clampedEvaluations = actuator.clampedEvaluations();
    stats.simulatedTime = double(std::max(0L, handler->lastHandledSample())) * Ts;
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runReferenceEngine(const EngineParams& engine, const PlantParams& plant,
                               SampledLoop& loop, long lastSample) {
    const auto start = Clock::now();
    EngineStats stats;
    stats.engine = "reference";
    const double Ts = engine.samplePeriod();
    ReferenceModel model(plant);
    const int N = model.numMasses();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.size());
    Eigen::VectorXd dx(model.size());
    double u = 0;  // command held before the first sample
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            if (!x.allFinite())
                throw std::runtime_error("non-finite plant state at t = " + std::to_string(k * Ts) + " s");
            PlantSample s;
            s.t = double(k) * Ts;
            s.valveSaturated = model.derivative(x, u, dx);
            s.x_table = x[0];
            s.v_table = x[1];
            s.a_table = dx[1];
            s.p_load = x[2];
            s.F_actuator = plant.table.pistonArea * x[2];
            for (int i = 0; i < N; ++i) {
                s.x_masses.push_back(x[3 + 2 * i]);
                s.a_masses.push_back(dx[4 + 2 * i]);
            }
            u = loop.onSample(k, s);
            if (k < lastSample) {
                stats.clampedEvaluations += model.advance(x, u, Ts, engine.substeps);
                stats.steps += engine.substeps;
            }
        }
    } catch (const std::exception& e) {
        stats.status = "failed";
        stats.message = e.what();
    }
    stats.realizations = 4 * stats.steps;
    stats.simulatedTime = double(std::max(0L, std::min(k, lastSample))) * Ts;
    stats.wallSeconds = secondsSince(start);
    return stats;
}

}  // namespace vrths
