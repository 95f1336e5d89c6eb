#include "HydraulicActuator.h"

#include <cmath>

using namespace SimTK;

namespace vrths {

HydraulicActuator::HydraulicActuator(const GeneralForceSubsystem& forces, const MobilizedBody& platen,
                                     const TableParams& params)
    : m_forces(forces), m_platen(platen), m_p(params) {}

void HydraulicActuator::realizeTopology(State& state) const {
    m_pressureIndex = m_forces.allocateZ(state, Vector(1, 0.0));
    m_commandIndex = m_forces.allocateDiscreteVariable(state, Stage::Dynamics, new Value<Real>(0.0));
}

void HydraulicActuator::setPressureErrorWeight(State& state) const {
    state.updZWeights(m_forces.getMySubsystemIndex())[m_pressureIndex] = 1.0 / m_p.supplyPressure;
}

double HydraulicActuator::loadPressure(const State& state) const {
    return m_forces.getZ(state)[m_pressureIndex];
}

void HydraulicActuator::setLoadPressure(State& state, double pL) const {
    m_forces.updZ(state)[m_pressureIndex] = pL;
}

double HydraulicActuator::actuatorForce(const State& state) const {
    return m_p.pistonArea * loadPressure(state);
}

double HydraulicActuator::command(const State& state) const {
    return Value<Real>::downcast(m_forces.getDiscreteVariable(state, m_commandIndex));
}

void HydraulicActuator::setCommand(State& state, double u) const {
    Value<Real>::updDowncast(m_forces.updDiscreteVariable(state, m_commandIndex)) = u;
}

void HydraulicActuator::calcForce(const State& state, Vector_<SpatialVec>& bodyForces,
                                  Vector_<Vec3>&, Vector&) const {
    // Eq. 13, second row: the piston pushes the platen with A_p * x3.
    m_platen.applyForceToBodyPoint(state, Vec3(0), Vec3(actuatorForce(state), 0, 0), bodyForces);
}

double HydraulicActuator::pressureRate(const State& state, bool& clamped) const {
    const double x1 = m_platen.getBodyOriginLocation(state)[0];
    const double x2 = m_platen.getBodyOriginVelocity(state)[0];
    const double x3 = loadPressure(state);
    const double e = command(state) - x1;  // (u - x1)
    const double sgn = e > 0 ? 1.0 : (e < 0 ? -1.0 : 0.0);
    double arg = m_p.supplyPressure - sgn * x3;  // p_s - sgn(u - x1) x3
    clamped = !(arg > 0);
    if (clamped) arg = 0;
    const double hydraulic = 4.0 * m_p.bulkModulus / m_p.volume;  // 4 beta_e / V_t
    return -hydraulic * (m_p.pistonArea * x2 + m_p.leakage * x3) +
           hydraulic * m_p.valveGain * m_p.kp * e * std::sqrt(arg / m_p.oilDensity);
}

bool HydraulicActuator::valveSaturated(const State& state) const {
    bool clamped = false;
    pressureRate(state, clamped);
    return clamped;
}

void HydraulicActuator::realizeAcceleration(const State& state) const {
    bool clamped = false;
    m_forces.updZDot(state)[m_pressureIndex] = pressureRate(state, clamped);
    if (clamped) ++m_clamped;
}

}  // namespace vrths
