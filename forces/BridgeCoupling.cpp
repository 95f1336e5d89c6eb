#include "BridgeCoupling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bridge/Midspan.h"
#include "bridge/QuarterVehicleChain.h"

// Using-declarations, not the using-directive: SimTK's generic operator
// templates would capture Eigen's internal comparisons.
using SimTK::GeneralForceSubsystem;
using SimTK::Pi;
using SimTK::State;
using SimTK::Vector;

namespace vrths {

BridgeCoupling::BridgeCoupling(const GeneralForceSubsystem& forces, const SpecimenDescription& specimen,
                               const ModalBridge& bridge, const VbiParams& vbi,
                               const TrackIrregularity& irregularity)
    : m_forces(forces),
      m_bridge(bridge),
      m_vbi(vbi),
      m_irregularity(irregularity),
      m_n(bridge.numModes()),
      m_wheelsets(specimen.numWheelsets()),
      m_tables(specimen.tables),
      m_trainWeight(vehicleTotalMass(vbi.trainVehicle) * vbi.gravity),
      m_trainIrregularity(irregularity, vbi.trainVehicleOffsets()) {
    if (m_wheelsets < 1 || m_wheelsets != vbi.physicalAxles || vbi.physicalAxle < 0 ||
        vbi.physicalAxle + vbi.physicalAxles > int(vbi.axleOffsets.size()))
        throw std::invalid_argument("BridgeCoupling: the specimen's " + std::to_string(m_wheelsets) +
                                    " wheel sets are not the consist's physical axles");
    m_G = Eigen::MatrixXd::Zero(m_wheelsets, m_wheelsets);
    m_wheelMass.resize(m_wheelsets);
    m_W.resize(m_wheelsets);
    for (int j = 0; j < m_tables; ++j) {
        const std::vector<int> on = specimen.wheelsetsOnTable(j);
        if (on.empty()) throw std::invalid_argument("BridgeCoupling: a table without a wheel set");
        m_tableFirst.push_back(on.front());
        for (int a : on)
            for (int b : on) m_G(a, b) = 1.0 / double(on.size());
    }
    for (int k = 0; k < m_wheelsets; ++k) {
        m_wheelMass[k] = specimen.wheelsets[size_t(k)].mass;
        m_W[k] = specimen.wheelsets[size_t(k)].weight * vbi.gravity;
    }
}

void BridgeCoupling::realizeTopology(State& state) const {
    m_z0 = m_forces.allocateZ(state, Vector(2 * m_n + numTrainChainStates(), 0.0));
    const std::vector<double> spans = spansAt(0.0);
    m_spans = m_forces.allocateDiscreteVariable(
        state, SimTK::Stage::Dynamics, new SimTK::Value<Vector>(Vector(int(spans.size()), spans.data())));
}

int BridgeCoupling::numTrainChainStates() const {
    return 2 * int(m_vbi.trainVehicle.masses.size()) * m_vbi.numTrainVehicles();
}

std::vector<double> BridgeCoupling::spansAt(double t) const {
    // 1 um past the axle: beyond a support it is at, short of the next one.
    std::vector<double> spans(m_vbi.axleOffsets.size(), -1.0);
    for (size_t i = 0; i < spans.size(); ++i)
        if (const auto on = m_bridge.spanAt(m_vbi.frontAt(t) - m_vbi.axleOffsets[i] + 1e-6))
            spans[i] = on->span;
    return spans;
}

void BridgeCoupling::updateSpans(State& state) const {
    const std::vector<double> spans = spansAt(state.getTime());
    SimTK::Value<Vector>::updDowncast(m_forces.updDiscreteVariable(state, m_spans)) =
        Vector(int(spans.size()), spans.data());
}

SimTK::Real SupportPassageHandler::getNextEventTime(const State& state, bool includeCurrentTime) const {
    const double t = state.getTime();
    const auto next = includeCurrentTime ? std::lower_bound(m_times.begin(), m_times.end(), t)
                                         : std::upper_bound(m_times.begin(), m_times.end(), t);
    return next == m_times.end() ? SimTK::Infinity : *next;
}

void SupportPassageHandler::handleEvent(State& state, SimTK::Real, bool& shouldTerminate) const {
    shouldTerminate = false;
    m_coupling.updateSpans(state);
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

BridgeCoupling::Contact BridgeCoupling::onTrack(const Vector& z, int span, double x, double z0, double dz,
                                                double ddz, Eigen::Ref<Eigen::VectorXd> phi) const {
    const double v = m_vbi.speed;
    const int N = m_bridge.modesPerSpan();
    Contact c;
    c.span = span;
    c.z = z0, c.ddz = ddz;
    c.x = z0;
    c.v = v * dz;
    if (span < 0) return c;
    // The span's mode shapes, continued to an axle a rounding error past its support.
    const double L = m_bridge.spanLength(span), local = x - m_bridge.spanStart(span);
    for (int n = 1; n <= N; ++n) {
        const int j = span * N + n - 1;
        const double kn = n * Pi / L, sn = std::sin(kn * local), cs = std::cos(kn * local);
        const double q = z[m_z0 + j], qd = z[m_z0 + m_n + j];
        phi[n - 1] = sn;
        c.x -= sn * q;
        c.v -= sn * qd + v * kn * cs * q;
        c.b += 2 * v * kn * cs * qd - v * v * kn * kn * sn * q;
    }
    return c;
}

void BridgeCoupling::physicalTrack(const State& state, std::vector<Contact>& c, Eigen::MatrixXd& phi) const {
    const Vector& z = m_forces.getZ(state);
    const Vector& spans = SimTK::Value<Vector>::downcast(m_forces.getDiscreteVariable(state, m_spans));
    const double front = m_vbi.frontAt(state.getTime());
    phi.resize(m_bridge.modesPerSpan(), m_wheelsets);
    c.resize(size_t(m_wheelsets));
    for (int k = 0; k < m_wheelsets; ++k) {
        const int i = m_vbi.physicalAxle + k;
        const double x = front - m_vbi.axleOffsets[size_t(i)];
        double z0 = 0, dz = 0, ddz = 0;
        if (m_irregularity.active()) m_irregularity.profile(x, z0, dz, ddz);
        c[size_t(k)] = onTrack(z, int(spans[i]), x, z0, dz, ddz, phi.col(k));
    }
}

void BridgeCoupling::wheelsets(const State& state, double* x, double* v) const {
    std::vector<Contact> c;
    Eigen::MatrixXd phi;
    physicalTrack(state, c, phi);
    for (int a = 0; a < m_wheelsets; ++a) {
        x[a] = v[a] = 0;
        for (int b = 0; b < m_wheelsets; ++b)
            if (m_G(a, b) != 0) x[a] += m_G(a, b) * c[size_t(b)].x, v[a] += m_G(a, b) * c[size_t(b)].v;
    }
}

BridgeCoupling::Axles BridgeCoupling::solve(const State& state, Vector* zdot) const {
    const Vector& z = m_forces.getZ(state);
    const Vector& spans = SimTK::Value<Vector>::downcast(m_forces.getDiscreteVariable(state, m_spans));
    const double t = state.getTime(), v = m_vbi.speed, front = m_vbi.frontAt(t);
    const int N = m_bridge.modesPerSpan(), K = m_wheelsets;
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;

    // The specimen's axles, its wheel sets on them (z_w = G y) and their forces.
    std::vector<Contact> pc;
    Eigen::MatrixXd phiP;
    physicalTrack(state, pc, phiP);
    Eigen::VectorXd y(K), yd(K), b(K), ddz(K);
    for (int k = 0; k < K; ++k) {
        const Contact& c = pc[size_t(k)];
        y[k] = c.x, yd[k] = c.v, b[k] = c.b, ddz[k] = c.ddz;
    }
    const Eigen::VectorXd zw = m_G * y, zwd = m_G * yd;
    Eigen::VectorXd F = Eigen::VectorXd::Zero(K);
    if (vehicleLoad && m_wheelsetForces) m_wheelsetForces(state, zw.data(), zwd.data(), F.data());
    const Eigen::VectorXd mw = vehicleLoad ? m_wheelMass : Eigen::VectorXd::Zero(K);
    // S: each axle's load without its q'' terms (R = S - G m_w G Phi^T q'').
    const Eigen::VectorXd S =
        vehicleLoad ? Eigen::VectorXd(m_W + m_G * (F + mw.cwiseProduct(m_G * (v * v * ddz - b))))
                    : Eigen::VectorXd(Eigen::VectorXd::Constant(K, m_vbi.force));

    // Free modal dynamics and the loads: acc = M^-1 (-C q' - K q + sum phi S).
    Eigen::VectorXd acc(m_n), invM(m_n);
    for (int span = 0; span < m_bridge.numSpans(); ++span)
        for (int n = 1; n <= N; ++n) {
            const int j = span * N + n - 1;
            const double wn = m_bridge.naturalFrequency(span, n), zeta = m_bridge.params().dampingRatio;
            invM[j] = 1.0 / m_bridge.modalMass(span);
            acc[j] = -2 * zeta * wn * z[m_z0 + m_n + j] - wn * wn * z[m_z0 + j];
        }
    for (int k = 0; k < K; ++k)
        if (const int span = pc[size_t(k)].span; span >= 0)
            acc.segment(span * N, N) += phiP.col(k) * (S[k] * invM[span * N]);

    // The massive wheels on the bridge: one column of U each (n-vectors).
    std::vector<Eigen::VectorXd> U;
    for (int k = 0; k < K; ++k) {
        if (mw[k] <= 0) continue;
        Eigen::VectorXd u = Eigen::VectorXd::Zero(m_n);
        bool on = false;
        for (int i = 0; i < K; ++i)
            if (const int span = pc[size_t(i)].span; span >= 0 && m_G(i, k) != 0) {
                u.segment(span * N, N) += phiP.col(i) * (m_G(i, k) * std::sqrt(mw[k]));
                on = true;
            }
        if (on) U.push_back(std::move(u));
    }

    // The train's other axles: constant loads, or the numerical vehicles
    // with their chains (VbiParams.h).
    const VehicleParams& tv = m_vbi.trainVehicle;
    const int chainSize = 2 * int(tv.masses.size()), J = m_vbi.numTrainVehicles();
    Eigen::VectorXd zj(J), dzj(J), ddzj(J), chain(chainSize), chainDot(chainSize), phi(N);
    if (J > 0) m_trainIrregularity.profile(front, zj, dzj, ddzj);
    double carbodyMax = 0;
    for (int i = 0, j = 0; i < int(m_vbi.axleOffsets.size()); ++i) {
        if (m_vbi.isPhysical(size_t(i)) || m_vbi.train == TrainKind::Off) continue;
        const int span = int(spans[i]);
        const double x = front - m_vbi.axleOffsets[size_t(i)];
        if (m_vbi.train == TrainKind::Constant) {
            if (span < 0) continue;
            const double L = m_bridge.spanLength(span), local = x - m_bridge.spanStart(span);
            for (int n = 1; n <= N; ++n)
                acc[span * N + n - 1] += std::sin(n * Pi / L * local) * m_vbi.axleLoad * invM[span * N];
            continue;
        }
        phi.setZero();
        const Contact c = onTrack(z, span, x, zj[j], dzj[j], ddzj[j], phi);
        const int base = m_z0 + 2 * m_n + chainSize * j;
        for (int s = 0; s < chainSize; ++s) chain[s] = z[base + s];
        const double primary = sprungChainDerivative(tv, c.x, c.v, chain, chainDot);
        carbodyMax = std::max(carbodyMax, std::abs(chainDot[chainSize - 1]));
        if (zdot)
            for (int s = 0; s < chainSize; ++s) (*zdot)[base + s] = chainDot[s];
        ++j;
        if (span < 0) continue;
        const double Sj = m_trainWeight + primary + tv.wheelMass * (v * v * c.ddz - c.b);
        acc.segment(span * N, N) += phi * (Sj * invM[span * N]);
        if (tv.wheelMass > 0) {
            Eigen::VectorXd u = Eigen::VectorXd::Zero(m_n);
            u.segment(span * N, N) = phi * std::sqrt(tv.wheelMass);
            U.push_back(std::move(u));
        }
    }

    // (M + U U^T)^-1 r = M^-1 r - M^-1 U (I + U^T M^-1 U)^-1 U^T M^-1 r.
    if (!U.empty()) {
        const int W = int(U.size());
        Eigen::MatrixXd Um(m_n, W);
        for (int a = 0; a < W; ++a) Um.col(a) = U[size_t(a)];
        const Eigen::MatrixXd MiU = invM.asDiagonal() * Um;
        const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(W, W) + Um.transpose() * MiU;
        acc -= MiU * C.ldlt().solve(Um.transpose() * acc);
    }

    Eigen::VectorXd ydd(K);
    for (int k = 0; k < K; ++k) {
        const int span = pc[size_t(k)].span;
        const double phiAcc = span >= 0 ? phiP.col(k).dot(acc.segment(span * N, N)) : 0.0;  // phi^T q''
        ydd[k] = -(phiAcc + b[k]) + v * v * ddz[k];
    }
    const Eigen::VectorXd zwdd = m_G * ydd;
    const Eigen::VectorXd R = vehicleLoad ? Eigen::VectorXd(m_W + m_G * (F + mw.cwiseProduct(zwdd))) : S;

    if (zdot)
        for (int j = 0; j < m_n; ++j) {
            (*zdot)[m_z0 + j] = z[m_z0 + m_n + j];
            (*zdot)[m_z0 + m_n + j] = acc[j];
        }
    Axles out;
    for (int first : m_tableFirst) {
        out.tableX.push_back(zw[first]);
        out.tableV.push_back(zwd[first]);
        out.tableA.push_back(zwdd[first]);
    }
    out.load.assign(R.data(), R.data() + K);
    out.track.assign(y.data(), y.data() + K);
    for (const Contact& c : pc) out.irregularity.push_back(c.z);
    out.trainCarbodyAccMax = carbodyMax;
    return out;
}

void BridgeCoupling::realizeAcceleration(const State& state) const { solve(state, &m_forces.updZDot(state)); }

BridgeCoupling::Axles BridgeCoupling::axles(const State& state) const { return solve(state, nullptr); }

double BridgeCoupling::midspanDeflection(const State& state, int span) const {
    const int N = m_bridge.modesPerSpan();
    return midspanDeflectionOf(m_forces.getZ(state), m_z0 + span * N, N);
}

}  // namespace vrths
