#include "BenchmarkActuator.h"

#include <algorithm>
#include <cmath>

using namespace SimTK;

namespace vrths {

namespace {
/// The error weights' force scale without a limit [N] (header).
constexpr double kForceScale = 8900.0;
}  // namespace

BenchmarkActuator::BenchmarkActuator(const GeneralForceSubsystem& forces, const MobilizedBody::Slider& rod,
                                     const BenchmarkActuatorParams& params)
    : m_forces(forces), m_rod(rod), m_p(params) {}

void BenchmarkActuator::realizeTopology(State& state) const {
    m_forcesIndex = m_forces.getMySubsystemIndex();
    m_z = int(m_forces.allocateZ(state, Vector(3, 0.0)));
    m_commandIndex = m_forces.allocateDiscreteVariable(state, Stage::Dynamics, new Value<Real>(0.0));
}

void BenchmarkActuator::realizeModel(State& state) const {
    m_matterIndex = m_rod.getMatterSubsystem().getMySubsystemIndex();
    m_rodQ = int(m_rod.getFirstQIndex(state));
    m_rodU = int(m_rod.getFirstUIndex(state));
}

void BenchmarkActuator::setErrorWeights(State& state) const {
    const double F = m_p.forceLimit > 0 ? m_p.forceLimit : kForceScale;
    Vector& w = state.updZWeights(m_forcesIndex);
    w[m_z] = 1.0 / (F * std::sqrt(m_p.beta2));
    w[m_z + 1] = 1.0 / (F * m_p.beta2);
    w[m_z + 2] = 1.0 / F;
}

double BenchmarkActuator::forceState(const State& state) const { return state.getZ(m_forcesIndex)[m_z + 2]; }

double BenchmarkActuator::actuatorForce(const State& state) const {
    const double f = forceState(state), limit = m_p.forceLimit;
    return limit > 0 ? std::clamp(f, -limit, limit) : f;
}

bool BenchmarkActuator::forceLimited(const State& state) const {
    return m_p.forceLimit > 0 && std::abs(forceState(state)) > m_p.forceLimit;
}

double BenchmarkActuator::command(const State& state) const {
    return static_cast<const Value<Real>&>(state.getDiscreteVariable(m_forcesIndex, m_commandIndex)).get();
}

void BenchmarkActuator::setCommand(State& state, double u) const {
    Value<Real>::updDowncast(m_forces.updDiscreteVariable(state, m_commandIndex)) = u;
}

void BenchmarkActuator::calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                  Vector& mobilityForces) const {
    mobilityForces[m_rodU] += actuatorForce(state);
}

void BenchmarkActuator::realizeAcceleration(const State& state) const {
    const double x = state.getQ(m_matterIndex)[m_rodQ], v = state.getU(m_matterIndex)[m_rodU];
    const Vector& z = state.getZ(m_forcesIndex);
    const double y = z[m_z], yRate = z[m_z + 1], f = z[m_z + 2];
    Vector& zdot = state.updZDot(m_forcesIndex);
    zdot[m_z] = yRate;
    zdot[m_z + 1] = m_p.a1beta0 * (m_p.gain * command(state) - x) - m_p.beta1 * yRate - m_p.beta2 * y;
    zdot[m_z + 2] = y - m_p.a2 * v - m_p.a3 * f;
}

}  // namespace vrths
