#include "Engines.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "CarEngines.h"
#include "FixedStepLoop.h"
#include "SimbodyLoop.h"
#include "SimbodyPlant.h"
#include "SimbodyStandardPlant.h"
#include "StandardEngine.h"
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

/// The quarter vehicle (or the bare table) on its table: ReferenceModel.
class QuarterReferencePlant final : public FixedStepPlant {
public:
    explicit QuarterReferencePlant(const PlantParams& plant)
        : m_model(plant), m_area(plant.table.pistonArea), m_x(size_t(m_model.size()), 0.0), m_dx(m_x) {}

    void sample(long, double t, const std::vector<double>& held, PlantSample& s) override {
        const int N = m_model.numMasses();
        s.t = t;
        s.valveSaturated = m_model.derivative(m_x.data(), held[0], m_dx.data());
        s.x_table = m_x[0];
        s.v_table = m_x[1];
        s.a_table = m_dx[1];
        s.p_load = m_x[2];
        s.F_actuator = m_area * m_x[2];
        s.x_masses.resize(size_t(N));
        s.a_masses.resize(size_t(N));
        for (int i = 0; i < N; ++i) {
            s.x_masses[size_t(i)] = m_x[size_t(3 + 2 * i)];
            s.a_masses[size_t(i)] = m_dx[size_t(4 + 2 * i)];
        }
    }
    long advance(double, double h, long substeps, const std::vector<double>& u) override {
        return m_model.advance(m_x.data(), u[0], h, substeps);
    }
    bool finite() const override { return allFinite(m_x.data(), m_x.size()); }

private:
    ReferenceModel m_model;
    double m_area;  // A_p [m^2]
    std::vector<double> m_x, m_dx;
};

/// The quarter vehicle on the bridge, its wheel on the track: StandardVbiModel.
class QuarterStandardPlant final : public BridgeModelPlant<StandardVbiModel> {
public:
    QuarterStandardPlant(const ModalBridge& bridge, const VbiParams& vbi,
                         const TrackIrregularity& irregularity, const PlantParams& plant)
        : BridgeModelPlant(bridge, vbi, irregularity, plant),
          m_masses(plant.numMasses()),
          m_names(midspanColumns(bridge.numSpans())) {}

    void sample(long, double t, const std::vector<double>&, PlantSample& s) override {
        StandardVbiModel::Outputs out;
        m_model.derivative(t, m_x, m_dx, &out);
        const int n = m_model.numModes();
        s.t = t;
        s.x_table = out.wheelX;
        s.v_table = out.wheelV;
        s.a_table = out.wheelA;
        s.x_masses.resize(size_t(m_masses));
        s.a_masses.resize(size_t(m_masses));
        for (int i = 0; i < m_masses; ++i) {
            s.x_masses[size_t(i)] = m_x[2 * n + 2 * i];
            s.a_masses[size_t(i)] = m_dx[2 * n + 2 * i + 1];
        }
        s.extras = {{"x_vehicle", m_vbi.positionAt(t)},
                    {"F_I", out.contactForce},
                    {"y_ref", out.wheelX},
                    {"irregularity", out.irregularity}};
        for (size_t j = 0; j < m_names.size(); ++j)
            s.extras.push_back({m_names[j], m_model.midspan(m_x, int(j))});
        if (m_vbi.train == TrainKind::Vehicles)
            s.extras.push_back({"a_train_carbody_max", out.trainCarbodyAccMax});
    }

private:
    int m_masses;
    std::vector<std::string> m_names;  // midspan_1..K
};

}  // namespace

double secondsSince(EngineClock::time_point start) {
    return std::chrono::duration<double>(EngineClock::now() - start).count();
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
            throw std::runtime_error("Simbody stopped before the last sample");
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
    QuarterReferencePlant model(plant);
    return runFixedStepLoop(model, "reference", engine.samplePeriod(), engine.substeps, loop, lastSample,
                            start);
}

EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    if (plant.isCar()) return runCarStandardEngine(engine, plant, setup, loop, lastSample);
    return runStandardModel<QuarterStandardPlant, SimbodyStandardPlant>(engine, plant, setup, loop,
                                                                        lastSample);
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
