#include "CarBridgeCoupling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bridge/Midspan.h"
#include "models/Specimen.h"

using SimTK::GeneralForceSubsystem;
using SimTK::Pi;
using SimTK::State;
using SimTK::Vector;

namespace vrths {

CarBridgeCoupling::CarBridgeCoupling(const GeneralForceSubsystem& forces, const ModalBridge& bridge,
                                     const VbiParams& vbi, const TrackIrregularity& irregularity,
                                     const PlantParams& plant)
    : m_forces(forces),
      m_bridge(bridge),
      m_vbi(vbi),
      m_irregularity(irregularity),
      m_plant(plant),
      m_n(bridge.numModes()),
      m_tables(plant.numTables()) {
    if (!plant.isCar() || vbi.axleOffsets.size() != 4)
        throw std::invalid_argument("CarBridgeCoupling: the plant is not the car on its four axles");
    m_G = tableMeans(m_tables);
}

void CarBridgeCoupling::realizeTopology(State& state) const {
    m_z0 = m_forces.allocateZ(state, Vector(2 * m_n, 0.0));
    m_spans = m_forces.allocateDiscreteVariable(state, SimTK::Stage::Dynamics,
                                                new SimTK::Value<SimTK::Vec4>(spansAt(0.0)));
}

SimTK::Vec4 CarBridgeCoupling::spansAt(double t) const {
    // 1 um past the axle: beyond a support it is at, short of the next one.
    SimTK::Vec4 spans(-1);
    for (int i = 0; i < 4; ++i)
        if (const auto on = m_bridge.spanAt(m_vbi.frontAt(t) - m_vbi.axleOffsets[size_t(i)] + 1e-6))
            spans[i] = on->span;
    return spans;
}

void CarBridgeCoupling::updateSpans(State& state) const {
    SimTK::Value<SimTK::Vec4>::updDowncast(m_forces.updDiscreteVariable(state, m_spans)) =
        spansAt(state.getTime());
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

void CarBridgeCoupling::setErrorWeights(State& state) const {
    Vector& w = state.updZWeights(m_forces.getMySubsystemIndex());
    for (int j = 0; j < m_n; ++j) {
        w[m_z0 + j] = 1.0 / 1e-3;
        w[m_z0 + m_n + j] = 1.0 / 1e-2;
    }
}

CarBridgeCoupling::Track CarBridgeCoupling::track(const State& state) const {
    const Vector& z = m_forces.getZ(state);
    const double t = state.getTime(), v = m_vbi.speed;
    const int N = m_bridge.modesPerSpan();
    Track tr;
    tr.Phi = Eigen::MatrixXd::Zero(m_n, 4);
    const SimTK::Vec4& spans =
        SimTK::Value<SimTK::Vec4>::downcast(m_forces.getDiscreteVariable(state, m_spans));
    for (int i = 0; i < 4; ++i) {
        const double x = m_vbi.frontAt(t) - m_vbi.axleOffsets[size_t(i)];
        double zi = 0, dz = 0, ddz = 0;
        if (m_irregularity.active()) m_irregularity.profile(x, zi, dz, ddz);
        tr.z[i] = zi, tr.ddz[i] = ddz;
        tr.y[i] = zi, tr.yd[i] = v * dz, tr.b[i] = 0;
        if (const int span = int(spans[i]); span >= 0) {
            // The span's mode shapes continued to an axle a rounding error past its support.
            tr.onBridge = true;
            const double L = m_bridge.spanLength(span), local = x - m_bridge.spanStart(span);
            for (int n = 1; n <= N; ++n) {
                const int j = span * N + n - 1;
                const double kn = n * Pi / L, sn = std::sin(kn * local), cs = std::cos(kn * local);
                const double q = z[m_z0 + j], qd = z[m_z0 + m_n + j];
                tr.Phi(j, i) = sn;
                tr.y[i] -= sn * q;
                tr.yd[i] -= sn * qd + v * kn * cs * q;
                tr.b[i] += 2 * v * kn * cs * qd - v * v * kn * kn * sn * q;
            }
        }
    }
    return tr;
}

void CarBridgeCoupling::wheelsets(const State& state, double* x, double* v) const {
    const Track tr = track(state);
    const Eigen::Vector4d zw = m_G * tr.y, zwd = m_G * tr.yd;
    for (int i = 0; i < 4; ++i) x[i] = zw[i], v[i] = zwd[i];
}

void CarBridgeCoupling::solve(const State& state, const Track& tr, Eigen::VectorXd& qdd,
                              Eigen::Vector4d& R) const {
    const Vector& z = m_forces.getZ(state);
    const CarParams& car = m_plant.car;
    const double v = m_vbi.speed;
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    const double mw = vehicleLoad ? car.wheelsetMass : 0.0;
    const Eigen::Vector4d zw = m_G * tr.y, zwd = m_G * tr.yd;
    Eigen::Vector4d F1 = Eigen::Vector4d::Zero();
    if (vehicleLoad) {
        if (!m_suspension) throw std::logic_error("CarBridgeCoupling: no suspension set");
        m_suspension->primaryForces(state, zw.data(), zwd.data(), F1.data());
    }
    const double W = car.axleWeight(m_vbi.gravity);
    // S: the loads that do not depend on q'' (R = S - m_w G Phi^T q'').
    const Eigen::Vector4d S = Eigen::Vector4d::Constant(W) + m_G * F1 + mw * (m_G * (v * v * tr.ddz - tr.b));
    const int N = m_bridge.modesPerSpan();
    Eigen::VectorXd invM(m_n);
    qdd.resize(m_n);
    for (int span = 0; span < m_bridge.numSpans(); ++span)
        for (int n = 1; n <= N; ++n) {
            const int j = span * N + n - 1;
            const double wn = m_bridge.naturalFrequency(span, n), zeta = m_bridge.params().dampingRatio;
            invM[j] = 1.0 / m_bridge.modalMass(span);
            qdd[j] = -2 * zeta * wn * z[m_z0 + m_n + j] - wn * wn * z[m_z0 + j];
        }
    qdd += invM.asDiagonal() * (tr.Phi * S);
    if (tr.onBridge && mw > 0) {
        // Woodbury: (M + U U^T)^-1 r = M^-1 r - M^-1 U (I + U^T M^-1 U)^-1 U^T M^-1 r.
        const Eigen::MatrixXd U = std::sqrt(mw) * tr.Phi * m_G;
        const Eigen::MatrixXd MiU = invM.asDiagonal() * U;
        const Eigen::Matrix4d C = Eigen::Matrix4d::Identity() + U.transpose() * MiU;
        qdd -= MiU * C.ldlt().solve(U.transpose() * qdd);
    }
    const Eigen::Vector4d ydd = -(tr.Phi.transpose() * qdd) - tr.b + v * v * tr.ddz;
    R = vehicleLoad ? Eigen::Vector4d(Eigen::Vector4d::Constant(W) + m_G * (F1 + mw * (m_G * ydd)))
                    : Eigen::Vector4d::Constant(W);
}

void CarBridgeCoupling::realizeAcceleration(const State& state) const {
    const Track tr = track(state);
    Eigen::VectorXd qdd;
    Eigen::Vector4d R;
    solve(state, tr, qdd, R);
    const Vector& z = m_forces.getZ(state);
    Vector& zdot = m_forces.updZDot(state);
    for (int j = 0; j < m_n; ++j) {
        zdot[m_z0 + j] = z[m_z0 + m_n + j];
        zdot[m_z0 + m_n + j] = qdd[j];
    }
}

CarBridgeCoupling::Axles CarBridgeCoupling::axles(const State& state) const {
    const Track tr = track(state);
    Eigen::VectorXd qdd;
    Eigen::Vector4d R;
    solve(state, tr, qdd, R);
    const double v = m_vbi.speed;
    const Eigen::Vector4d ydd = -(tr.Phi.transpose() * qdd) - tr.b + v * v * tr.ddz;
    const Eigen::Vector4d zw = m_G * tr.y, zwd = m_G * tr.yd, zwdd = m_G * ydd;
    Axles a;
    for (int j = 0; j < m_tables; ++j) {
        const int first = wheelsetsOnTable(m_tables, j).front();
        a.tableX.push_back(zw[first]);
        a.tableV.push_back(zwd[first]);
        a.tableA.push_back(zwdd[first]);
    }
    a.load.assign(R.data(), R.data() + 4);
    a.track.assign(tr.y.data(), tr.y.data() + 4);
    a.irregularity.assign(tr.z.data(), tr.z.data() + 4);
    return a;
}

double CarBridgeCoupling::midspanDeflection(const State& state, int span) const {
    const int N = m_bridge.modesPerSpan();
    return midspanDeflectionOf(m_forces.getZ(state), m_z0 + span * N, N);
}

}  // namespace vrths
