#include "SpecimenDynamics.h"

namespace vrths {

SpecimenDynamics::SpecimenDynamics(const SpecimenDescription& d)
    : m_n(d.numCoordinates()), m_w(d.numWheelsets()), m_inertia(size_t(m_n), 0.0) {
    for (int b = 0; b < d.numBodies(); ++b) {
        const SpecimenBody& body = d.bodies[size_t(b)];
        m_inertia[size_t(d.bounceIndex(b))] = body.mass;
        if (body.pitches) m_inertia[size_t(d.pitchIndex(b))] = body.pitchInertia;
    }
    const auto point = [&d](const SpecimenPoint& p) {
        Point q;
        if (p.onWheelset()) {
            q.wheelset = p.wheelset;
        } else {
            q.bounce = d.bounceIndex(p.body);
            q.pitch = d.pitchIndex(p.body);
            q.xi = p.xi;
        }
        return q;
    };
    for (const SpecimenElement& e : d.elements)
        m_elements.push_back({point(e.upper), point(e.lower), e.stiffness, e.damping});
}

}  // namespace vrths
