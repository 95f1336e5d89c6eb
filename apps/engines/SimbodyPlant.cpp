#include "SimbodyPlant.h"

#include "SimbodyBuild.h"
#include "forces/SpecimenSuspension.h"

using namespace SimTK;

namespace vrths {

SimbodyPlant::SimbodyPlant(const PlantParams& params) : m_matter(m_system), m_forces(m_system) {
    const SpecimenDescription d = describeSpecimen(params);
    const int T = params.numTables();
    std::vector<MobilizedBody> carriers(size_t(d.numWheelsets()));
    for (int j = 0; j < T; ++j) {
        const std::vector<int> on = d.wheelsetsOnTable(j);
        double mass = params.carrierMass(j), at = 0;
        for (int i : on) {
            mass += d.wheelsets[size_t(i)].mass;
            at += d.wheelsets[size_t(i)].xi / double(on.size());
        }
        // A translating body: only the mass matters, the unit inertia keeps it valid.
        m_platens.emplace_back(m_matter.updGround(), Transform(Vec3(0, -at, 0)),
                               Body::Rigid(MassProperties(mass, Vec3(0), UnitInertia(1))), Transform());
        for (int i : on) carriers[size_t(i)] = m_platens.back();
    }
    m_specimen = std::make_unique<SimbodySpecimen>(m_matter, d);
    if (!d.elements.empty()) Force::Custom(m_forces, new SpecimenSuspension(*m_specimen, d, carriers));
    for (const SpecimenAnchor& a : d.anchors) {
        Force::MobilityLinearSpring(m_forces, m_platens[size_t(a.table)], MobilizerQIndex(0), a.stiffness,
                                    0.0);
        Force::MobilityLinearDamper(m_forces, m_platens[size_t(a.table)], MobilizerUIndex(0), a.damping);
    }
    for (int j = 0; j < T && params.benchmarkActuator(); ++j) {
        auto* actuator = new BenchmarkActuator(m_forces, m_platens[size_t(j)], params.benchmarkParams(j));
        Force::Custom(m_forces, actuator);
        m_benchmarks.push_back(actuator);
    }
    for (int j = 0; j < T && !params.benchmarkActuator(); ++j) {
        // The fast path (header): it saves a fifth of the realizations, bit-identical results.
        auto* actuator = new HydraulicActuator(m_forces, m_platens[size_t(j)], params.tableParams(j),
                                               CommandInvalidation::PressureRateOnly);
        Force::Custom(m_forces, actuator);  // the force subsystem owns it
        m_actuators.push_back(actuator);
    }
    m_rates.resize(size_t(m_specimen->numCoordinates()));
}

State SimbodyPlant::makeInitialState() {
    requireConsistentSimbody();  // a mismatch would crash in realizeTopology()
    State state = m_system.realizeTopology();
    m_system.realizeModel(state);
    for (const auto* a : m_actuators) a->setPressureErrorWeight(state);
    for (const auto* a : m_benchmarks) a->setErrorWeights(state);
    return state;
}

PlantSample SimbodyPlant::sample(const State& state) const {
    PlantSample s;
    s.t = state.getTime();
    s.tables.resize(m_platens.size());
    for (size_t j = 0; j < m_platens.size(); ++j) {
        const MobilizedBody::Slider& p = m_platens[j];
        TableSample& t = s.table(j);
        t = {p.getOneQ(state, 0), p.getOneU(state, 0), p.getOneUDot(state, 0)};
        if (m_benchmarks.empty()) {
            const HydraulicActuator& a = *m_actuators[j];
            t.p_load = a.loadPressure(state);
            t.F_actuator = a.actuatorForce(state);
            t.valveSaturated = a.valveSaturated(state);
        } else {
            const BenchmarkActuator& a = *m_benchmarks[j];
            t.p_load = 0;  // the benchmark's actuator has no pressure state
            t.F_actuator = a.actuatorForce(state);
            t.valveSaturated = a.forceLimited(state);
        }
    }
    const size_t n = m_rates.size();
    s.x_masses.resize(n);
    s.a_masses.resize(n);
    m_specimen->coordinates(state, s.x_masses.data(), m_rates.data());
    m_specimen->accelerations(state, s.a_masses.data());
    return s;
}

void SimbodyPlant::setCommands(State& state, const std::vector<double>& u) const {
    for (size_t j = 0; j < m_actuators.size(); ++j) m_actuators[j]->setCommand(state, u[j]);
    for (size_t j = 0; j < m_benchmarks.size(); ++j) m_benchmarks[j]->setCommand(state, u[j]);
}

long SimbodyPlant::clampedEvaluations() const {
    long n = 0;
    for (const auto* a : m_actuators) n += a->clampedEvaluations();
    return n;
}

}  // namespace vrths
