#include "SimbodyCarPlant.h"

#include "SimbodyBuild.h"
#include "models/Specimen.h"

using namespace SimTK;

namespace vrths {

SimbodyCarPlant::SimbodyCarPlant(const PlantParams& params)
    : m_params(params), m_matter(m_system), m_forces(m_system) {
    const int N = params.tables;
    const std::vector<double> xi = carWheelsetPositions(params.car);
    std::array<MobilizedBody, 4> carriers;
    for (int j = 0; j < N; ++j) {
        const std::vector<int> on = wheelsetsOnTable(N, j);
        double mass = params.tableParams(j).platenMass, at = 0;
        for (int i : on) {
            mass += params.car.wheelsetMass;
            at += xi[size_t(i)] / double(on.size());
        }
        // A translating body: only the mass matters, the unit inertia keeps it valid.
        m_platens.emplace_back(m_matter.updGround(), Transform(Vec3(0, -at, 0)),
                               Body::Rigid(MassProperties(mass, Vec3(0), UnitInertia(1))), Transform());
        for (int i : on) carriers[size_t(i)] = m_platens.back();
    }
    m_car = std::make_unique<SimbodyCar>(m_matter, params.car);
    Force::Custom(m_forces, new CarSuspension(m_car->bodies(), params.car, carriers));
    for (int j = 0; j < N; ++j) {
        // The fast path of the held command: no force of this plant reads u
        // (checked at the first sample by each actuator).
        auto* actuator = new HydraulicActuator(m_forces, m_platens[size_t(j)], params.tableParams(j),
                                               CommandInvalidation::PressureRateOnly);
        Force::Custom(m_forces, actuator);  // the force subsystem owns it
        m_actuators.push_back(actuator);
    }
}

State SimbodyCarPlant::makeInitialState() {
    requireConsistentSimbody();  // a mismatch would crash in realizeTopology()
    State state = m_system.realizeTopology();
    m_system.realizeModel(state);
    for (const auto* a : m_actuators) a->setPressureErrorWeight(state);
    return state;
}

PlantSample SimbodyCarPlant::sample(const State& state) const {
    PlantSample s;
    s.t = state.getTime();
    for (int j = 0; j < numTables(); ++j) {
        const MobilizedBody::Slider& p = m_platens[size_t(j)];
        const HydraulicActuator& a = *m_actuators[size_t(j)];
        TableSample t;
        t.x_table = p.getOneQ(state, 0);
        t.v_table = p.getOneU(state, 0);
        t.a_table = p.getOneUDot(state, 0);
        t.p_load = a.loadPressure(state);
        t.F_actuator = a.actuatorForce(state);
        t.valveSaturated = a.valveSaturated(state);
        s.setTable(size_t(j), t);
    }
    s.x_masses.resize(6);
    s.a_masses.resize(6);
    double u[6];
    m_car->coordinates(state, s.x_masses.data(), u);
    m_car->accelerations(state, s.a_masses.data());
    return s;
}

void SimbodyCarPlant::setCommands(State& state, const std::vector<double>& u) const {
    for (size_t j = 0; j < m_actuators.size(); ++j) m_actuators[j]->setCommand(state, u[j]);
}

long SimbodyCarPlant::clampedEvaluations() const {
    long n = 0;
    for (const auto* a : m_actuators) n += a->clampedEvaluations();
    return n;
}

}  // namespace vrths
