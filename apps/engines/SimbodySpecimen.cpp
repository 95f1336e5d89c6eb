#include "SimbodySpecimen.h"

using namespace SimTK;

namespace vrths {

SimbodySpecimen::SimbodySpecimen(SimbodyMatterSubsystem& matter, const SpecimenDescription& description) {
    for (const SpecimenBody& b : description.bodies) {
        const Transform rest(Vec3(double(b.level), -b.xi, 0));
        if (b.pitches) {
            m_bounce.emplace_back(matter.updGround(), rest, Body::Massless(), Transform());
            m_pitch.emplace_back(m_bounce.back(), Transform(),
                                 Body::Rigid(MassProperties(b.mass, Vec3(0), Inertia(b.pitchInertia))),
                                 Transform());
            m_body.push_back(m_pitch.back());
            m_coordinates += 2;
        } else {
            m_bounce.emplace_back(matter.updGround(), rest,
                                  Body::Rigid(MassProperties(b.mass, Vec3(0), UnitInertia(1))), Transform());
            m_pitch.emplace_back();
            m_body.push_back(m_bounce.back());
            m_coordinates += 1;
        }
        m_pitches.push_back(b.pitches ? 1 : 0);
        m_restX.push_back(double(b.level));
    }
}

void SimbodySpecimen::coordinates(const State& state, double* q, double* u) const {
    int k = 0;
    for (int b = 0; b < numBodies(); ++b) {
        q[k] = m_bounce[size_t(b)].getOneQ(state, 0);
        u[k++] = m_bounce[size_t(b)].getOneU(state, 0);
        if (!pitches(b)) continue;
        q[k] = m_pitch[size_t(b)].getOneQ(state, 0);
        u[k++] = m_pitch[size_t(b)].getOneU(state, 0);
    }
}

void SimbodySpecimen::accelerations(const State& state, double* udot) const {
    int k = 0;
    for (int b = 0; b < numBodies(); ++b) {
        udot[k++] = m_bounce[size_t(b)].getOneUDot(state, 0);
        if (pitches(b)) udot[k++] = m_pitch[size_t(b)].getOneUDot(state, 0);
    }
}

}  // namespace vrths
