#include "SimbodyCar.h"

using namespace SimTK;

namespace vrths {

SimbodyCar::SimbodyCar(SimbodyMatterSubsystem& matter, const CarParams& car) {
    const double lc = car.halfBogieSpacing;
    const double level[3] = {kBodyLevel, kBogieLevel, kBogieLevel};
    const double y[3] = {0.0, -lc, lc};  // xi = 0, +l_c, -l_c along -Y
    const double mass[3] = {car.bodyMass, car.bogieMass, car.bogieMass};
    const double inertia[3] = {car.bodyPitchInertia, car.bogiePitchInertia, car.bogiePitchInertia};
    for (int b = 0; b < 3; ++b) {
        m_bounce[size_t(b)] = MobilizedBody::Slider(matter.updGround(), Transform(Vec3(level[b], y[b], 0)),
                                                    Body::Massless(), Transform());
        m_pitch[size_t(b)] = MobilizedBody::Pin(
            m_bounce[size_t(b)], Transform(),
            Body::Rigid(MassProperties(mass[b], Vec3(0), Inertia(inertia[b]))), Transform());
        m_bodies.body[size_t(b)] = m_pitch[size_t(b)];
        m_bodies.restX[size_t(b)] = level[b];
    }
}

void SimbodyCar::coordinates(const State& state, double* q, double* u) const {
    for (int b = 0; b < 3; ++b) {
        q[2 * b] = m_bounce[size_t(b)].getOneQ(state, 0);
        q[2 * b + 1] = m_pitch[size_t(b)].getOneQ(state, 0);
        u[2 * b] = m_bounce[size_t(b)].getOneU(state, 0);
        u[2 * b + 1] = m_pitch[size_t(b)].getOneU(state, 0);
    }
}

void SimbodyCar::accelerations(const State& state, double* udot) const {
    for (int b = 0; b < 3; ++b) {
        udot[2 * b] = m_bounce[size_t(b)].getOneUDot(state, 0);
        udot[2 * b + 1] = m_pitch[size_t(b)].getOneUDot(state, 0);
    }
}

void SimbodyCar::setCoordinates(State& state, const double* q, const double* u) const {
    for (int b = 0; b < 3; ++b) {
        m_bounce[size_t(b)].setOneQ(state, 0, q[2 * b]);
        m_pitch[size_t(b)].setOneQ(state, 0, q[2 * b + 1]);
        m_bounce[size_t(b)].setOneU(state, 0, u[2 * b]);
        m_pitch[size_t(b)].setOneU(state, 0, u[2 * b + 1]);
    }
}

}  // namespace vrths
