#include "BridgeCoupling.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "bridge/Midspan.h"
#include "bridge/QuarterVehicleChain.h"

// Using-declarations, not the using-directive: SimTK's generic operator
// templates would capture Eigen's internal comparisons.
using SimTK::GeneralForceSubsystem;
using SimTK::MobilizedBody;
using SimTK::Pi;
using SimTK::SpatialVec;
using SimTK::State;
using SimTK::Vec3;
using SimTK::Vector;
using SimTK::Vector_;

namespace vrths {

BridgeCoupling::BridgeCoupling(const GeneralForceSubsystem& forces, std::optional<MobilizedBody> firstMass,
                               const ModalBridge& bridge, const VbiParams& vbi,
                               const TrackIrregularity& irregularity, const BridgeCouplingVehicle& vehicle)
    : m_forces(forces),
      m_firstMass(std::move(firstMass)),
      m_bridge(bridge),
      m_vbi(vbi),
      m_irregularity(irregularity),
      m_vehicle(vehicle),
      m_n(bridge.numModes()),
      m_trainWeight(vehicleTotalMass(vbi.trainVehicle) * vbi.gravity),
      m_trainIrregularity(irregularity, vbi.trainVehicleOffsets()) {}

void BridgeCoupling::realizeTopology(State& state) const {
    m_z0 = m_forces.allocateZ(state, Vector(2 * m_n + numTrainChainStates(), 0.0));
}

int BridgeCoupling::numTrainChainStates() const {
    return 2 * int(m_vbi.trainVehicle.masses.size()) * m_vbi.numTrainVehicles();
}

void BridgeCoupling::setErrorWeights(State& state) const {
    Vector& w = state.updZWeights(m_forces.getMySubsystemIndex());
    for (int j = 0; j < m_n; ++j) {
        w[m_z0 + j] = 1.0 / 1e-3;        // q: unit change 1 mm
        w[m_z0 + m_n + j] = 1.0 / 1e-2;  // q': unit change 1 cm/s
    }
    for (int i = 0; i < numTrainChainStates(); ++i)  // numerical vehicles: 1 mm, 1 cm/s
        w[m_z0 + 2 * m_n + i] = i % 2 == 0 ? 1.0 / 1e-3 : 1.0 / 1e-2;
}

double BridgeCoupling::primaryForce(const State& state, double xw, double vw) const {
    if (!m_firstMass) return 0.0;
    const double x1 = m_firstMass->getOneQ(state, 0), v1 = m_firstMass->getOneU(state, 0);
    return m_vehicle.primaryStiffness * (xw - x1) + m_vehicle.primaryDamping * (vw - v1);
}

BridgeCoupling::Wheel BridgeCoupling::solve(const State& state, Vector* zdot, bool kinematicsOnly) const {
    const Vector& z = m_forces.getZ(state);
    const double t = state.getTime(), v = m_vbi.speed;
    const int N = m_bridge.modesPerSpan();
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;

    // Every wheel on the track: the physical one (c = 0) and the numerical
    // vehicles' (c = 1 + j), each with its kinematics from the modes of the
    // span under it, its mass m_w and the force S of its vehicle that does
    // not depend on q'' (R = S - m_w phi^T q'').
    struct Contact {
        std::optional<SpanPoint> on;
        double mass = 0;             // m_w [kg] (0: no inertia coupling)
        double x = 0, v = 0, b = 0;  // x_w, x_w', b
        double z = 0, ddz = 0;       // z(x), z''(x)
        double S = 0;                // [N]
        double primary = 0;          // F_0 of its chain [N]
    };
    const int J = m_vbi.numTrainVehicles();
    Eigen::MatrixXd phis(N, 1 + J);  // column c: phi_n(x) of contact c on its span
    int next = 0;
    // prof: z, z', z'' given (the numerical wheels), else from the profile
    auto onTrack = [&](double x, double mass, const double* prof) {
        Contact c;
        auto phi = phis.col(next++);
        c.on = m_bridge.spanAt(x);
        c.mass = mass;
        double dz = 0;
        if (prof)
            c.z = prof[0], dz = prof[1], c.ddz = prof[2];
        else if (m_irregularity.active())
            m_irregularity.profile(x, c.z, dz, c.ddz);
        c.x = c.z;
        c.v = v * dz;
        if (c.on) {
            const double L = m_bridge.spanLength(c.on->span);
            for (int n = 1; n <= N; ++n) {
                const int j = c.on->span * N + n - 1;
                const double kn = n * Pi / L, sn = std::sin(kn * c.on->x), cs = std::cos(kn * c.on->x);
                const double q = z[m_z0 + j], qd = z[m_z0 + m_n + j];
                phi[n - 1] = sn;
                c.x -= sn * q;
                c.v -= sn * qd + v * kn * cs * q;
                c.b += 2 * v * kn * cs * qd - v * v * kn * kn * sn * q;
            }
        }
        return c;
    };
    std::vector<Contact> contacts;
    contacts.reserve(size_t(1 + J));
    contacts.push_back(onTrack(m_vbi.positionAt(t), vehicleLoad ? m_vehicle.wheelMass : 0.0, nullptr));
    {
        Contact& c = contacts.front();
        c.primary = primaryForce(state, c.x, c.v);
        c.S = vehicleLoad ? m_vehicle.totalMass * m_vbi.gravity + c.primary + c.mass * (v * v * c.ddz - c.b)
                          : m_vbi.force;
    }
    if (kinematicsOnly) {
        Wheel w;
        w.x = contacts.front().x;
        w.v = contacts.front().v;
        w.irregularity = contacts.front().z;
        return w;
    }
    const VehicleParams& tv = m_vbi.trainVehicle;
    const int chainSize = 2 * int(tv.masses.size());
    Eigen::VectorXd chain(chainSize), chainDot(chainSize);
    double carbodyMax = 0;
    Eigen::VectorXd zj(J), dzj(J), ddzj(J);
    m_trainIrregularity.profile(m_vbi.frontAt(t), zj, dzj, ddzj);
    m_vbi.forEachTrainVehicle(t, [&](int j, double x) {
        const double prof[3] = {zj[j], dzj[j], ddzj[j]};
        Contact c = onTrack(x, tv.wheelMass, prof);
        const int base = m_z0 + 2 * m_n + chainSize * j;
        for (int i = 0; i < chainSize; ++i) chain[i] = z[base + i];
        c.primary = sprungChainDerivative(tv, c.x, c.v, chain, chainDot);
        c.S = m_trainWeight + c.primary + c.mass * (v * v * c.ddz - c.b);
        carbodyMax = std::max(carbodyMax, std::abs(chainDot[chainSize - 1]));
        if (zdot)
            for (int i = 0; i < chainSize; ++i) (*zdot)[base + i] = chainDot[i];
        contacts.push_back(c);
    });

    // Free modal dynamics and the loads: acc = M^-1 (-C q' - K q + sum phi S).
    Eigen::VectorXd acc(m_n);
    for (int span = 0; span < m_bridge.numSpans(); ++span)
        for (int n = 1; n <= N; ++n) {
            const int j = span * N + n - 1;
            const double wn = m_bridge.naturalFrequency(span, n);
            const double zeta = m_bridge.params().dampingRatio;
            acc[j] = -2 * zeta * wn * z[m_z0 + m_n + j] - wn * wn * z[m_z0 + j];
        }
    // The full train's other axles: constant loads at their positions (VbiParams.h).
    m_vbi.forEachTrainLoad(t, [&](double x, double F) {
        if (const auto at = m_bridge.spanAt(x)) {
            const double L = m_bridge.spanLength(at->span), M = m_bridge.modalMass(at->span);
            for (int n = 1; n <= N; ++n) acc[at->span * N + n - 1] += std::sin(n * Pi / L * at->x) * F / M;
        }
    });
    for (int c = 0; c < int(contacts.size()); ++c)
        if (const auto& on = contacts[size_t(c)].on)
            acc.segment(on->span * N, N) +=
                phis.col(c) * (contacts[size_t(c)].S / m_bridge.modalMass(on->span));
    // The wheels' masses on the bridge: (M + Phi D Phi^T)^-1 by the Woodbury
    // identity with the symmetric capacitance matrix of the massive wheels
    // on the bridge, C = I + D^1/2 Phi^T M^-1 Phi D^1/2 (wheels on different
    // spans do not couple), solved by LDL^T:
    //   q'' = acc - M^-1 Phi D^1/2 C^-1 D^1/2 Phi^T acc.
    std::vector<int> massive;
    for (int c = 0; c < int(contacts.size()); ++c)
        if (contacts[size_t(c)].on && contacts[size_t(c)].mass > 0) massive.push_back(c);
    const int W = int(massive.size());
    if (W > 0) {
        Eigen::MatrixXd C = Eigen::MatrixXd::Identity(W, W);
        Eigen::VectorXd rhs(W), scale(W);
        for (int a = 0; a < W; ++a) {
            const int ia = massive[size_t(a)];
            const Contact& ca = contacts[size_t(ia)];
            scale[a] = std::sqrt(ca.mass / m_bridge.modalMass(ca.on->span));  // (m_w / M)^1/2
            rhs[a] = std::sqrt(ca.mass) * phis.col(ia).dot(acc.segment(ca.on->span * N, N));
            for (int b = 0; b < a; ++b) {
                const int ib = massive[size_t(b)];
                if (contacts[size_t(ib)].on->span != ca.on->span) continue;
                C(a, b) = C(b, a) = scale[a] * scale[b] * phis.col(ia).dot(phis.col(ib));
            }
            C(a, a) += scale[a] * scale[a] * phis.col(ia).squaredNorm();
        }
        const Eigen::VectorXd u = C.ldlt().solve(rhs);
        for (int a = 0; a < W; ++a) {
            const int ia = massive[size_t(a)];
            const Contact& ca = contacts[size_t(ia)];
            acc.segment(ca.on->span * N, N) -=
                phis.col(ia) * (std::sqrt(ca.mass) / m_bridge.modalMass(ca.on->span) * u[a]);
        }
    }

    const Contact& p = contacts.front();
    Wheel w;
    w.x = p.x;
    w.v = p.v;
    w.irregularity = p.z;
    double phiAcc = 0;  // phi^T q''
    if (p.on) phiAcc = phis.col(0).dot(acc.segment(p.on->span * N, N));
    w.a = -(phiAcc + p.b) + v * v * p.ddz;
    w.contactForce = vehicleLoad ? m_vehicle.totalMass * m_vbi.gravity + p.primary + m_vehicle.wheelMass * w.a
                                 : m_vbi.force;
    w.trainCarbodyAccMax = carbodyMax;
    if (zdot)
        for (int j = 0; j < m_n; ++j) {
            (*zdot)[m_z0 + j] = z[m_z0 + m_n + j];
            (*zdot)[m_z0 + m_n + j] = acc[j];
        }
    return w;
}

BridgeCoupling::Wheel BridgeCoupling::wheel(const State& state) const { return solve(state, nullptr); }

void BridgeCoupling::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                               Vector&) const {
    if (!m_firstMass) return;
    const Wheel w = solve(state, nullptr, true);
    m_firstMass->applyForceToBodyPoint(state, Vec3(0), Vec3(primaryForce(state, w.x, w.v), 0, 0), bodyForces);
}

void BridgeCoupling::realizeAcceleration(const State& state) const { solve(state, &m_forces.updZDot(state)); }

double BridgeCoupling::midspanDeflection(const State& state, int span) const {
    const int N = m_bridge.modesPerSpan();
    return midspanDeflectionOf(m_forces.getZ(state), m_z0 + span * N, N);
}

}  // namespace vrths
