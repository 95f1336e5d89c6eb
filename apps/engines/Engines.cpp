#include "Engines.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "CarEngines.h"
#include "SimbodyLoop.h"
#include "SimbodyPlant.h"
#include "SimbodyStandardPlant.h"
#include "bridge/StandardVbiModel.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/loop/SimbodySampledLoopHandler.h"
#include "models/ReferenceModel.h"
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

double secondsSince(EngineClock::time_point start) {
    return std::chrono::duration<double>(EngineClock::now() - start).count();
}

void finishFixedStepRun(SampledLoop& loop, long k, long lastSample, double Ts, EngineStats& stats) {
    loop.flushStream();  // the streamed rows are part of the run's cost
    stats.realizations = 4 * stats.steps;
    stats.simulatedTime = double(std::max(0L, std::min(k, lastSample))) * Ts;
    takeLoopStatus(loop, stats);
}

void takeLoopStatus(const SampledLoop& loop, EngineStats& stats) {
    if (const auto& stop = loop.stop()) {
        stats.status = stop->status;
        stats.message = stop->message;
    }
}

void runSimbodyLoop(SimTK::MultibodySystem& system, const std::function<SimTK::State()>& makeState,
                    const EngineParams& engine, SampledLoop& loop, long lastSample,
                    SimbodySampledLoopHandler::Sense sense, SimbodySampledLoopHandler::Hold hold,
                    EngineStats& stats) {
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
            throw std::runtime_error("Simbody stopped at t = " + std::to_string(integ->getTime()) +
                                     " s before the last sample");
    } catch (const std::exception& e) {
        loop.engineFailure(integ->getTime(), "numerical.integrator", oneLine(e.what()));
    }
    loop.flushStream();  // the streamed rows are part of the run's cost
    stats.steps = integ->getNumStepsTaken();
    stats.realizations = integ->getNumRealizations();
    stats.simulatedTime = double(std::max(0L, handler->lastHandledSample())) * Ts;
    takeLoopStatus(loop, stats);
}

EngineStats runSimbodyEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                             long lastSample) {
    if (plant.isCar()) return runSimbodyCarEngine(engine, plant, loop, lastSample);
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "simbody";
    SimbodyPlant model(plant);
    const HydraulicActuator& actuator = model.getActuator();
    runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [&actuator](SimTK::State& s, const std::vector<double>& u) { actuator.setCommand(s, u[0]); }, stats);
    stats.clampedEvaluations = actuator.clampedEvaluations();
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                               long lastSample) {
    if (plant.isCar()) return runCarReferenceEngine(engine, plant, loop, lastSample);
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "reference";
    const double Ts = engine.samplePeriod();
    ReferenceModel model(plant);
    const int N = model.numMasses();
    loop.reserveRows(lastSample + 1);
    std::vector<double> x(size_t(model.size()), 0.0), dx(size_t(model.size()), 0.0);
    PlantSample s;  // one sample's storage, reused
    s.x_masses.resize(size_t(N));
    s.a_masses.resize(size_t(N));
    double u = 0;  // command held before the first sample
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            // A non-finite state shows in the sample and trips the loop's
            // numerical.non_finite check (that row is recorded).
            s.t = double(k) * Ts;
            s.valveSaturated = model.derivative(x.data(), u, dx.data());
            s.x_table = x[0];
            s.v_table = x[1];
            s.a_table = dx[1];
            s.p_load = x[2];
            s.F_actuator = plant.table.pistonArea * x[2];
            for (int i = 0; i < N; ++i) {
                s.x_masses[size_t(i)] = x[size_t(3 + 2 * i)];
                s.a_masses[size_t(i)] = dx[size_t(4 + 2 * i)];
            }
            u = loop.onSample(k, s);
            if (loop.stopRequested()) break;
            if (k < lastSample) {
                stats.clampedEvaluations += model.advance(x.data(), u, Ts, engine.substeps);
                stats.steps += engine.substeps;
            }
        }
    } catch (const std::exception& e) {
        loop.engineFailure(double(k) * Ts, "numerical.integrator", oneLine(e.what()));
    }
    finishFixedStepRun(loop, k, lastSample, Ts, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    if (plant.isCar()) return runCarStandardEngine(engine, plant, setup, loop, lastSample);
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = engine.engine;
    const double Ts = engine.samplePeriod();
    const ModalBridge bridge(setup.bridge, Ts);
    const TrackIrregularity irregularity(setup.irregularity);
    if (engine.engine == "simbody") {
        SimbodyStandardPlant model(plant, bridge, setup.vbi, irregularity);
        runSimbodyLoop(
            model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
            [&model](const SimTK::State& s) { return model.sample(s); },
            [](SimTK::State&, const std::vector<double>&) {}, stats);
    } else {
        StandardVbiModel model(bridge, setup.vbi, irregularity, plant);
        // RK4 is stable for |lambda| h < 2.8: the bridge's highest mode sets
        // the substep (with 10 modes per 66 m span reference.substeps = 4
        // suffices; 40 modes need ~10 per 1 ms sample).
        double omegaMax = 0;
        for (double f : bridge.naturalFrequenciesHz()) omegaMax = std::max(omegaMax, 2 * M_PI * f);
        const long substeps = std::max(engine.substeps, long(std::ceil(omegaMax * Ts / 2.0)));
        const int n = model.numModes(), N = plant.numMasses(), spans = bridge.numSpans();
        const auto names = midspanColumns(spans);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(model.size()), dx(model.size());
        long k = 0;
        try {
            for (k = 0; k <= lastSample; ++k) {
                const double t = double(k) * Ts;
                StandardVbiModel::Outputs out;
                model.derivative(t, x, dx, &out);
                PlantSample s;
                s.t = t;
                s.x_table = out.wheelX;
                s.v_table = out.wheelV;
                s.a_table = out.wheelA;
                for (int i = 0; i < N; ++i) {
                    s.x_masses.push_back(x[2 * n + 2 * i]);
                    s.a_masses.push_back(dx[2 * n + 2 * i + 1]);
                }
                s.extras = {{"x_vehicle", setup.vbi.positionAt(t)},
                            {"F_I", out.contactForce},
                            {"y_ref", out.wheelX},
                            {"irregularity", out.irregularity}};
                for (int j = 0; j < spans; ++j) s.extras.push_back({names[size_t(j)], model.midspan(x, j)});
                if (setup.vbi.train == TrainKind::Vehicles)
                    s.extras.push_back({"a_train_carbody_max", out.trainCarbodyAccMax});
                loop.onSample(k, s);
                if (loop.stopRequested()) break;
                if (k < lastSample) {
                    model.advance(t, x, Ts, substeps);
                    stats.steps += substeps;
                }
            }
        } catch (const std::exception& e) {
            loop.engineFailure(double(k) * Ts, "numerical.integrator", oneLine(e.what()));
        }
        finishFixedStepRun(loop, k, lastSample, Ts, stats);
    }
    stats.wallSeconds = secondsSince(start);
    return stats;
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
