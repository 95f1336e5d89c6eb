#include "CarSuspension.h"

using namespace SimTK;

namespace vrths {

namespace {
constexpr int kBogieOf[4] = {1, 1, 2, 2};             // j(i) + 1: the body index of wheel set i's bogie
constexpr double kAhead[4] = {1.0, -1.0, 1.0, -1.0};  // r_i
}  // namespace

CarSuspension::CarSuspension(const CarBodies& bodies, const CarParams& car,
                             const std::array<MobilizedBody, 4>& carriers)
    : m_bodies(bodies), m_car(car), m_carriers(carriers) {
    for (int i = 0; i < 4; ++i) {
        const MobilizedBody& c = carriers[size_t(i)];
        // The carrier's rest position: its default inboard frame (Ground is at 0).
        m_carrierRestX[size_t(i)] = c.isGround() ? 0.0 : c.getDefaultInboardFrame().p()[0];
    }
}

CarSuspension::CarSuspension(const CarBodies& bodies, const CarParams& car, const WheelsetMotion& motion)
    : m_bodies(bodies), m_car(car), m_motion(&motion) {}

void CarSuspension::wheelsetMotion(const State& state, double* x, double* v) const {
    if (m_motion) {
        m_motion->wheelsets(state, x, v);
        return;
    }
    for (int i = 0; i < 4; ++i) {
        const MobilizedBody& carrier = (*m_carriers)[size_t(i)];
        x[i] = carrier.isGround() ? 0.0 : carrier.getBodyOriginLocation(state)[0] - m_carrierRestX[size_t(i)];
        v[i] = carrier.isGround() ? 0.0 : carrier.getBodyOriginVelocity(state)[0];
    }
}

void CarSuspension::primaryForces(const State& state, const double* x, const double* v, double* F1) const {
    for (int i = 0; i < 4; ++i) {
        double xb, vb;
        pointAlongX(state, kBogieOf[i], boxStation(i), xb, vb);
        F1[i] = m_car.primaryStiffness * (x[i] - xb) + m_car.primaryDamping * (v[i] - vb);
    }
}

Vec3 CarSuspension::boxStation(int wheelset) const {
    return Vec3(0, -kAhead[wheelset] * m_car.halfWheelbase, 0);  // xi = r_i l_t along -Y
}

Vec3 CarSuspension::pivotStation(int bogie) const {
    return Vec3(0, -(bogie == 0 ? 1.0 : -1.0) * m_car.halfBogieSpacing, 0);  // xi = s_j l_c along -Y
}

void CarSuspension::pointAlongX(const State& state, int b, const Vec3& p, double& x, double& v) const {
    const MobilizedBody& body = m_bodies.body[size_t(b)];
    x = body.findStationLocationInGround(state, p)[0] - m_bodies.restX[size_t(b)];
    v = body.findStationVelocityInGround(state, p)[0];
}

void CarSuspension::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                              Vector&) const {
    const CarParams& c = m_car;
    // Secondary: bogie centre against the body's pivot.
    for (int j = 0; j < 2; ++j) {
        double xt, vt, xp, vp;
        pointAlongX(state, 1 + j, Vec3(0), xt, vt);
        pointAlongX(state, 0, pivotStation(j), xp, vp);
        const double F = c.secondaryStiffness * (xt - xp) + c.secondaryDamping * (vt - vp);
        m_bodies.body[0].applyForceToBodyPoint(state, pivotStation(j), Vec3(F, 0, 0), bodyForces);
        m_bodies.body[size_t(1 + j)].applyForceToBodyPoint(state, Vec3(0), Vec3(-F, 0, 0), bodyForces);
    }
    // Primary: the wheel set against the bogie's axle box; the reaction on
    // the wheel set's carrier (a kinematic wheel set's goes to the bridge).
    double xw[4], vw[4], F1[4];
    wheelsetMotion(state, xw, vw);
    primaryForces(state, xw, vw, F1);
    for (int i = 0; i < 4; ++i) {
        m_bodies.body[size_t(kBogieOf[i])].applyForceToBodyPoint(state, boxStation(i), Vec3(F1[i], 0, 0),
                                                                 bodyForces);
        if (m_carriers && !(*m_carriers)[size_t(i)].isGround())
            (*m_carriers)[size_t(i)].applyForceToBodyPoint(state, Vec3(0), Vec3(-F1[i], 0, 0), bodyForces);
    }
}

Real CarSuspension::calcPotentialEnergy(const State& state) const {
    const CarParams& c = m_car;
    double energy = 0, v;
    for (int j = 0; j < 2; ++j) {
        double xt, xp;
        pointAlongX(state, 1 + j, Vec3(0), xt, v);
        pointAlongX(state, 0, pivotStation(j), xp, v);
        energy += 0.5 * c.secondaryStiffness * (xt - xp) * (xt - xp);
    }
    double xw[4], vw[4];
    wheelsetMotion(state, xw, vw);
    for (int i = 0; i < 4; ++i) {
        double xb;
        pointAlongX(state, kBogieOf[i], boxStation(i), xb, v);
        energy += 0.5 * c.primaryStiffness * (xw[i] - xb) * (xw[i] - xb);
    }
    return energy;
}

}  // namespace vrths
