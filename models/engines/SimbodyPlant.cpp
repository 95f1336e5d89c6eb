#include "SimbodyPlant.h"

using namespace SimTK;

namespace vrths {

namespace {
Body::Rigid pointMass(double m) {
    // A translating body: only the mass matters; the unit inertia keeps the
    // mass properties valid.
    return Body::Rigid(MassProperties(m, Vec3(0), UnitInertia(1)));
}

}  // namespace

std::vector<MobilizedBody::Slider> addSprungChain(SimbodyMatterSubsystem& matter, GeneralForceSubsystem& forces,
                                                  const VehicleParams& vehicle, int numMasses,
                                                  const MobilizedBody* lower) {
    std::vector<MobilizedBody::Slider> masses;
    masses.reserve(size_t(numMasses));  // `lower` points into it
    const double spacing = SimbodyPlant::kSpacing;
    for (int i = 0; i < numMasses; ++i) {
        const Transform restPosition(Vec3((i + 1) * spacing, 0, 0));
        MobilizedBody::Slider mass(matter.updGround(), restPosition, pointMass(vehicle.masses[size_t(i)]),
                                   Transform());
        const double k = vehicle.stiffnesses[size_t(i)], c = vehicle.dampings[size_t(i)];
        if (lower) {
            if (k > 0) Force::TwoPointLinearSpring(forces, *lower, Vec3(0), mass, Vec3(0), k, spacing);
            if (c > 0) Force::TwoPointLinearDamper(forces, *lower, Vec3(0), mass, Vec3(0), c);
        }
        masses.push_back(mass);
        lower = &masses.back();
    }
    return masses;
}

SimbodyPlant::SimbodyPlant(const PlantParams& params)
    : m_params(params), m_matter(m_system), m_forces(m_system) {
    const Transform atOrigin;
    m_platen = MobilizedBody::Slider(m_matter.updGround(), atOrigin,
                                     pointMass(params.table.platenMass), atOrigin);
    if (params.specimen && params.vehicle.wheelMass > 0)
        MobilizedBody::Weld(m_platen, atOrigin, pointMass(params.vehicle.wheelMass), atOrigin);

    m_masses = addSprungChain(m_matter, m_forces, params.vehicle, params.numMasses(), &m_platen);

    auto* actuator = new HydraulicActuator(m_forces, m_platen, params.table);
    Force::Custom(m_forces, actuator);  // the force subsystem owns it
    m_actuator = actuator;
}

State SimbodyPlant::makeInitialState() {
    State state = m_system.realizeTopology();
    m_system.realizeModel(state);
    m_actuator->setPressureErrorWeight(state);
    return state;
}

PlantSample SimbodyPlant::sample(const State& state) const {
    PlantSample s;
    s.t = state.getTime();
    s.x_table = m_platen.getOneQ(state, 0);
    s.v_table = m_platen.getOneU(state, 0);
    s.a_table = m_platen.getOneUDot(state, 0);
    s.p_load = m_actuator->loadPressure(state);
    s.F_actuator = m_actuator->actuatorForce(state);
    for (const auto& m : m_masses) {
        s.x_masses.push_back(m.getOneQ(state, 0));
        s.a_masses.push_back(m.getOneUDot(state, 0));
    }
    s.valveSaturated = m_actuator->valveSaturated(state);
    return s;
}

}  // namespace vrths
