#include "HydraulicActuator.h"

#include <cmath>

using namespace SimTK;

namespace vrths {

HydraulicActuator::HydraulicActuator(const GeneralForceSubsystem& forces, const MobilizedBody::Slider& platen,
                                     const TableParams& params)
    : m_forces(forces), m_platen(platen), m_p(params) {}

void HydraulicActuator::realizeTopology(State& state) const {
    m_forcesIndex = m_forces.getMySubsystemIndex();
    m_pressureIndex = m_forces.allocateZ(state, Vector(1, 0.0));
    // Invalidates only Report: setCommand updates p_L', the one realized
    // quantity that depends on u (header).
    m_commandIndex = m_forces.allocateDiscreteVariable(state, Stage::Report, new Value<Real>(0.0));
}

void HydraulicActuator::realizeModel(State& state) const {
    m_matterIndex = m_platen.getMatterSubsystem().getMySubsystemIndex();
    m_platenQ = int(m_platen.getFirstQIndex(state));
    m_platenU = int(m_platen.getFirstUIndex(state));
}

void HydraulicActuator::setPressureErrorWeight(State& state) const {
    state.updZWeights(m_forces.getMySubsystemIndex())[m_pressureIndex] = 1.0 / m_p.supplyPressure;
}

double HydraulicActuator::loadPressure(const State& state) const {
    return state.getZ(m_forcesIndex)[m_pressureIndex];
}

void HydraulicActuator::setLoadPressure(State& state, double pL) const {
    m_forces.updZ(state)[m_pressureIndex] = pL;
}

double HydraulicActuator::actuatorForce(const State& state) const {
    return m_p.pistonArea * loadPressure(state);
}

double HydraulicActuator::command(const State& state) const {
    // The variable is a Value<Real> by construction (realizeTopology).
    return static_cast<const Value<Real>&>(state.getDiscreteVariable(m_forcesIndex, m_commandIndex)).get();
}

void HydraulicActuator::setCommand(State& state, double u) const {
    Value<Real>::updDowncast(m_forces.updDiscreteVariable(state, m_commandIndex)) = u;
    if (state.getSystemStage() >= Stage::Acceleration) writePressureRate(state);
}

void HydraulicActuator::calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                  Vector& mobilityForces) const {
    // Eq. 13, second row: the piston pushes the platen with A_p * x3.
    mobilityForces[m_platenU] += actuatorForce(state);
}

double HydraulicActuator::pressureRate(const State& state, bool& clamped) const {
    const double x1 = state.getQ(m_matterIndex)[m_platenQ];
    const double x2 = state.getU(m_matterIndex)[m_platenU];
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

void HydraulicActuator::writePressureRate(const State& state) const {
    bool clamped = false;
    state.updZDot(m_forcesIndex)[m_pressureIndex] = pressureRate(state, clamped);
    if (clamped) ++m_clamped;
}

void HydraulicActuator::realizeAcceleration(const State& state) const { writePressureRate(state); }

}  // namespace vrths
