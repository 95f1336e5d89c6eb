#include "BridgeCoupling.h"

#include <cmath>

using namespace SimTK;

namespace vrths {

BridgeCoupling::BridgeCoupling(const GeneralForceSubsystem& forces, std::optional<MobilizedBody> firstMass,
                               const ModalBridge& bridge, const VbiParams& vbi,
                               const TrackIrregularity& irregularity, const BridgeCouplingVehicle& vehicle)
    : m_forces(forces), m_firstMass(std::move(firstMass)), m_bridge(bridge), m_vbi(vbi),
      m_irregularity(irregularity), m_vehicle(vehicle), m_n(bridge.numModes()) {}

void BridgeCoupling::realizeTopology(State& state) const {
    m_z0 = m_forces.allocateZ(state, Vector(2 * m_n, 0.0));
}

void BridgeCoupling::setErrorWeights(State& state) const {
    Vector& w = state.updZWeights(m_forces.getMySubsystemIndex());
    for (int j = 0; j < m_n; ++j) {
        w[m_z0 + j] = 1.0 / 1e-3;        // q: unit change 1 mm
        w[m_z0 + m_n + j] = 1.0 / 1e-2;  // q': unit change 1 cm/s
    }
}

double BridgeCoupling::primaryForce(const State& state, double xw, double vw) const {
    if (!m_firstMass) return 0.0;
    const double x1 = m_firstMass->getOneQ(state, 0), v1 = m_firstMass->getOneU(state, 0);
    return m_vehicle.primaryStiffness * (xw - x1) + m_vehicle.primaryDamping * (vw - v1);
}

BridgeCoupling::Wheel BridgeCoupling::solve(const State& state, Vector* qdd) const {
    const Vector& z = m_forces.getZ(state);
    const double t = state.getTime(), v = m_vbi.speed, xv = m_vbi.positionAt(t);
    const int N = m_bridge.modesPerSpan();
    const std::optional<SpanPoint> on = m_bridge.spanAt(xv);

    Wheel w;
    double dz = 0, ddz = 0;
    if (m_irregularity.active()) m_irregularity.profile(xv, w.irregularity, dz, ddz);

    // Wheel kinematics from the modes of the span under it.
    double phiMphi = 0, b = 0;  // phi^T M^-1 phi, b
    w.x = w.irregularity;
    w.v = v * dz;
    if (on) {
        const double L = m_bridge.spanLength(on->span);
        for (int n = 1; n <= N; ++n) {
            const int j = on->span * N + n - 1;
            const double kn = n * Pi / L, s = std::sin(kn * on->x), c = std::cos(kn * on->x);
            const double phi = s, dphi = kn * c, ddphi = -kn * kn * s;
            const double q = z[m_z0 + j], qd = z[m_z0 + m_n + j];
            w.x -= phi * q;
            w.v -= phi * qd + v * dphi * q;
            b += 2 * v * dphi * qd + v * v * ddphi * q;
            phiMphi += phi * phi / m_bridge.modalMass(on->span);
        }
    }
    const double F1 = primaryForce(state, w.x, w.v);
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    const double mw = vehicleLoad ? m_vehicle.wheelMass : 0.0;
    const double S = vehicleLoad ? m_vehicle.totalMass * m_vbi.gravity + F1 + mw * (v * v * ddz - b)
                                 : m_vbi.force;

    // Free modal dynamics r = -C q' - K q, then the loaded span's modes by
    // Sherman-Morrison: q'' = M^-1 rhs - M^-1 phi (m_w phi^T M^-1 rhs) / (1 + m_w phi^T M^-1 phi).
    Vector local(qdd ? 0 : m_n);
    Vector& acc = qdd ? *qdd : local;
    acc.resize(m_n);
    for (int span = 0; span < m_bridge.numSpans(); ++span)
        for (int n = 1; n <= N; ++n) {
            const int j = span * N + n - 1;
            const double wn = m_bridge.naturalFrequency(span, n);
            const double zeta = m_bridge.params().dampingRatio;
            acc[j] = -2 * zeta * wn * z[m_z0 + m_n + j] - wn * wn * z[m_z0 + j];  // M^-1 r
        }
    // The full train's other axles: constant loads at their positions (VbiParams.h).
    m_vbi.forEachTrainLoad(t, [&](double x, double F) {
        if (const auto at = m_bridge.spanAt(x)) {
            const double L = m_bridge.spanLength(at->span), M = m_bridge.modalMass(at->span);
            for (int n = 1; n <= N; ++n) acc[at->span * N + n - 1] += std::sin(n * Pi / L * at->x) * F / M;
        }
    });
    double phiAcc = 0;  // phi^T q''
    if (on) {
        const double L = m_bridge.spanLength(on->span), M = m_bridge.modalMass(on->span);
        double phiRhs = 0;  // phi^T M^-1 rhs
        for (int n = 1; n <= N; ++n) {
            const int j = on->span * N + n - 1;
            const double phi = std::sin(n * Pi / L * on->x);
            acc[j] += phi * S / M;
            phiRhs += phi * acc[j];
        }
        const double correction = mw * phiRhs / (1 + mw * phiMphi);
        for (int n = 1; n <= N; ++n) {
            const int j = on->span * N + n - 1;
            const double phi = std::sin(n * Pi / L * on->x);
            acc[j] -= phi / M * correction;
            phiAcc += phi * acc[j];
        }
    }
    w.a = -(phiAcc + b) + v * v * ddz;
    w.contactForce = vehicleLoad ? m_vehicle.totalMass * m_vbi.gravity + F1 + m_vehicle.wheelMass * w.a
                                 : m_vbi.force;
    return w;
}

BridgeCoupling::Wheel BridgeCoupling::wheel(const State& state) const { return solve(state, nullptr); }

void BridgeCoupling::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                               Vector&) const {
    if (!m_firstMass) return;
    const Wheel w = wheel(state);
    m_firstMass->applyForceToBodyPoint(state, Vec3(0), Vec3(primaryForce(state, w.x, w.v), 0, 0), bodyForces);
}

void BridgeCoupling::realizeAcceleration(const State& state) const {
    Vector qdd(m_n);
    solve(state, &qdd);
    Vector& zdot = m_forces.updZDot(state);
    const Vector& z = m_forces.getZ(state);
    for (int j = 0; j < m_n; ++j) {
        zdot[m_z0 + j] = z[m_z0 + m_n + j];
        zdot[m_z0 + m_n + j] = qdd[j];
    }
}

double BridgeCoupling::midspanDeflection(const State& state, int span) const {
    const Vector& z = m_forces.getZ(state);
    const int N = m_bridge.modesPerSpan();
    double w = 0;
    for (int n = 1; n <= N; ++n) w += std::sin(n * Pi / 2) * z[m_z0 + span * N + n - 1];
    return w;
}

}  // namespace vrths
