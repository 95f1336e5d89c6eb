#include "SpecimenDynamics.h"

#include <stdexcept>

namespace vrths {

SpecimenDynamics::SpecimenDynamics(const SpecimenDescription& d, const std::vector<int>& wheelsetAt)
    : m_n(d.numCoordinates()), m_inertia(size_t(m_n), 0.0) {
    if (int(wheelsetAt.size()) != d.numWheelsets())
        throw std::invalid_argument("SpecimenDynamics: one state slot per wheel set");
    for (int b = 0; b < d.numBodies(); ++b) {
        const SpecimenBody& body = d.bodies[size_t(b)];
        m_inertia[size_t(d.bounceIndex(b))] = body.mass;
        if (body.pitches) m_inertia[size_t(d.pitchIndex(b))] = body.pitchInertia;
    }
    const int n = m_n;
    const auto point = [&](const SpecimenPoint& p) {
        Point q;
        if (p.onWheelset()) {
            q.z = wheelsetAt[size_t(p.wheelset)];
            q.v = q.z + 1;
            return q;
        }
        q.z = d.bounceIndex(p.body);
        q.v = n + q.z;
        if (d.pitchIndex(p.body) >= 0 && p.xi != 0) {  // at xi = 0 the pitch neither moves it nor is moved
            q.pz = d.pitchIndex(p.body);
            q.pv = n + q.pz;
            q.xi = p.xi;
        }
        return q;
    };
    for (const SpecimenElement& e : d.elements) {
        if (e.upper.onWheelset())
            throw std::invalid_argument("SpecimenDynamics: element " + e.name +
                                        "'s upper point is a wheel set");
        const Element el{point(e.upper), point(e.lower), e.stiffness, e.damping};
        (el.lower.pz >= 0 ? m_other : el.upper.pz >= 0 ? m_upperPitch : m_bounce).push_back(el);
    }
}

}  // namespace vrths
