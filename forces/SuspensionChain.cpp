#include "SuspensionChain.h"

#include <stdexcept>

using namespace SimTK;

namespace vrths {

SuspensionChain::SuspensionChain(std::optional<MobilizedBody> lower, std::vector<MobilizedBody> masses,
                                 std::vector<double> stiffnesses, std::vector<double> dampings)
    : m_k(std::move(stiffnesses)), m_c(std::move(dampings)), m_first(lower ? 1 : 0) {
    if (m_k.size() != masses.size() || m_c.size() != masses.size())
        throw std::invalid_argument("SuspensionChain: one stiffness and one damping per mass");
    if (lower) m_bodies.push_back(*lower);
    for (auto& m : masses) m_bodies.push_back(std::move(m));
}

void SuspensionChain::realizeModel(State& state) const {
    // Model stage fixes the mobilities' q and u layout: look the indices up once.
    m_q.clear();
    m_u.clear();
    if (!m_bodies.empty()) m_matter = m_bodies.front().getMatterSubsystem().getMySubsystemIndex();
    for (const MobilizedBody& b : m_bodies) {
        m_q.push_back(int(b.getFirstQIndex(state)));
        m_u.push_back(int(b.getFirstUIndex(state)));
    }
}

void SuspensionChain::calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                Vector& mobilityForces) const {
    if (m_bodies.size() < 2) return;  // a single mass without a lower body: nothing here
    const Vector& q = state.getQ(m_matter);
    const Vector& u = state.getU(m_matter);
    double xLo = q[m_q[0]], vLo = u[m_u[0]];
    for (size_t b = 1; b < m_bodies.size(); ++b) {
        const size_t i = b - size_t(m_first);  // the suspension between bodies b-1 and b
        const double x = q[m_q[b]], v = u[m_u[b]];
        const double F = m_k[i] * (xLo - x) + m_c[i] * (vLo - v);  // on body b, along +X
        mobilityForces[m_u[b]] += F;
        mobilityForces[m_u[b - 1]] -= F;
        xLo = x;
        vLo = v;
    }
}

Real SuspensionChain::calcPotentialEnergy(const State& state) const {
    Real energy = 0;
    if (m_bodies.size() < 2) return energy;
    const Vector& q = state.getQ(m_matter);
    for (size_t b = 1; b < m_bodies.size(); ++b) {
        const double stretch = q[m_q[b]] - q[m_q[b - 1]];
        energy += 0.5 * m_k[b - size_t(m_first)] * stretch * stretch;
    }
    return energy;
}

}  // namespace vrths
