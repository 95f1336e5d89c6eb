#include "CarStandardModel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "Midspan.h"
#include "SupportPassage.h"
#include "models/Rk4.h"
#include "models/Specimen.h"

namespace vrths {

CarStandardModel::CarStandardModel(const ModalBridge& bridge, const VbiParams& vbi,
                                   const TrackIrregularity& irregularity, const PlantParams& plant)
    : m_bridge(bridge),
      m_vbi(vbi),
      m_axleIrregularity(irregularity, vbi.axleOffsets),
      m_plant(plant),
      m_n(bridge.numModes()),
      m_tables(plant.numTables()) {
    if (!plant.isCar() || vbi.axleOffsets.size() != 4)
        throw std::invalid_argument("CarStandardModel: the plant is not the car on its four axles");
    const SpecimenMatrices m = carMatrices(plant.car);
    m_M = m.M, m_K = m.K, m_C = m.C, m_Kw = m.Kw, m_Cw = m.Cw;
    m_E = carAxleBoxMap(plant.car);
    m_G = tableMeans(m_tables);
    for (auto* v : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) v->resize(size());
    for (auto* v : {&m_z, &m_dz, &m_ddz}) v->resize(4);
    m_kinks = supportPassageTimes(bridge, vbi);
    m_modalMass.resize(m_n), m_modalDamping.resize(m_n), m_modalStiffness.resize(m_n);
    const int modes = bridge.modesPerSpan();
    for (int span = 0; span < bridge.numSpans(); ++span)
        for (int k = 1; k <= modes; ++k) {
            const int j = span * modes + k - 1;
            const double w = bridge.naturalFrequency(span, k), md = bridge.modalMass(span);
            m_modalMass[j] = md;
            m_modalDamping[j] = 2 * bridge.params().dampingRatio * w * md;
            m_modalStiffness[j] = w * w * md;
        }
}

void CarStandardModel::derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                                  Outputs* out) const {
    derivative(t, t, s, ds, out);
}

void CarStandardModel::derivative(double t, double spanTime, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                                  Outputs* out) const {
    const int n = m_n, modes = m_bridge.modesPerSpan();
    const double v = m_vbi.speed;
    const auto q = s.head(n), qd = s.segment(n, n);
    const auto qv = s.segment(2 * n, 6), qvd = s.segment(2 * n + 6, 6);

    // Each axle on the track (header comment): phi_i, y_i, y_i', b_i, z_i''.
    Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, 4);
    Eigen::Vector4d y, yd, b, ddz, z;
    bool onBridge = false;
    // RK4 evaluates each substep's middle twice and its end again as the
    // next one's start: the profile of the last front position is kept.
    const double front = m_vbi.frontAt(t);
    if (!(front == m_profileFront)) {
        m_axleIrregularity.profile(front, m_z, m_dz, m_ddz);  // zeros without an irregularity
        m_profileFront = front;
    }
    for (int i = 0; i < 4; ++i) {
        const double x = front - m_vbi.axleOffsets[size_t(i)];
        const double dz = m_dz[i];
        z[i] = m_z[i], ddz[i] = m_ddz[i];
        double phiq = 0, phiqd = 0, dphiq = 0, dphiqd = 0, ddphiq = 0;
        if (const auto on = m_bridge.spanAt(m_vbi.frontAt(spanTime) - m_vbi.axleOffsets[size_t(i)])) {
            onBridge = true;
            const double L = m_bridge.spanLength(on->span), local = x - m_bridge.spanStart(on->span);
            for (int k = 1; k <= modes; ++k) {
                const int j = on->span * modes + k - 1;
                const double a = k * M_PI / L, sn = std::sin(a * local), cs = std::cos(a * local);
                Phi(j, i) = sn;
                phiq += sn * q[j], phiqd += sn * qd[j];
                dphiq += a * cs * q[j], dphiqd += a * cs * qd[j];
                ddphiq += -a * a * sn * q[j];
            }
        }
        y[i] = -phiq + z[i];
        yd[i] = -(phiqd + v * dphiq) + v * dz;
        b[i] = 2 * v * dphiqd + v * v * ddphiq;
    }
    // The car on its platens.
    const Eigen::Vector4d zw = m_G * y, zwd = m_G * yd;
    const Eigen::VectorXd qvdd =
        m_M.diagonal().cwiseInverse().asDiagonal() * (-m_C * qvd - m_K * qv + m_Kw * zw + m_Cw * zwd);
    const CarParams& car = m_plant.car;
    const Eigen::Vector4d F1 =
        car.primaryStiffness * (zw - m_E * qv) + car.primaryDamping * (zwd - m_E * qvd);
    // The bridge: (M_b + m_w Phi G Phi^T) q'' = rhs.
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    const double mw = vehicleLoad ? car.wheelsetMass : 0.0;
    const Eigen::Vector4d W = Eigen::Vector4d::Constant(car.axleWeight(m_vbi.gravity));
    const Eigen::Vector4d S =
        vehicleLoad ? Eigen::Vector4d(W + m_G * F1 + mw * (m_G * (v * v * ddz - b))) : W;
    Eigen::VectorXd qdd = (-m_modalDamping.cwiseProduct(qd) - m_modalStiffness.cwiseProduct(q) + Phi * S)
                              .cwiseQuotient(m_modalMass);
    if (onBridge && mw > 0) {
        // (D + Phi C Phi^T) q'' = rhs with D the diagonal modal mass and
        // C = m_w G of rank 4 at most (G may be singular): by the Woodbury
        // identity q'' = D^-1 rhs - D^-1 Phi (I + C Phi^T D^-1 Phi)^-1 C Phi^T D^-1 rhs,
        // a 4 x 4 solve instead of an n x n one. I + C P (P = Phi^T D^-1 Phi
        // >= 0) has the eigenvalues of I + P^1/2 C P^1/2 >= 1: never singular.
        const Eigen::MatrixXd DPhi = m_modalMass.cwiseInverse().asDiagonal() * Phi;
        const Eigen::Matrix4d C = mw * m_G;
        const Eigen::Matrix4d S4 = Eigen::Matrix4d::Identity() + C * (Phi.transpose() * DPhi);
        qdd -= DPhi * S4.partialPivLu().solve(C * (Phi.transpose() * qdd));
    }
    ds.head(n) = qd;
    ds.segment(n, n) = qdd;
    ds.segment(2 * n, 6) = qvd;
    ds.segment(2 * n + 6, 6) = qvdd;

    if (out) {
        const Eigen::Vector4d ydd = -(Phi.transpose() * qdd) - b + v * v * ddz;
        const Eigen::Vector4d zwdd = m_G * ydd;
        const Eigen::Vector4d R = vehicleLoad ? Eigen::Vector4d(W + m_G * (F1 + mw * zwdd)) : W;
        out->tableX.clear(), out->tableV.clear(), out->tableA.clear();
        for (int j = 0; j < m_tables; ++j) {
            const int first = wheelsetsOnTable(m_tables, j).front();
            out->tableX.push_back(zw[first]);
            out->tableV.push_back(zwd[first]);
            out->tableA.push_back(zwdd[first]);
        }
        out->axleLoad.assign(R.data(), R.data() + 4);
        out->axleTrack.assign(y.data(), y.data() + 4);
        out->irregularity.assign(z.data(), z.data() + 4);
        out->carAcceleration.assign(qvdd.data(), qvdd.data() + 6);
    }
}

void CarStandardModel::advance(double t, Eigen::VectorXd& s, double h, long substeps) {
    const double dt = h / double(substeps);
    for (long i = 0; i < substeps; ++i) {
        // The substep split at every kink inside it (a sliver of less than
        // 1e-9 of the substep is not worth a step: it is left as it is).
        const double t0 = t + double(i) * dt, t1 = t0 + dt;
        double a = t0;
        auto kink = std::upper_bound(m_kinks.begin(), m_kinks.end(), t0 + 1e-9 * dt);
        while (a < t1) {
            const double b = (kink != m_kinks.end() && *kink < t1 - 1e-9 * dt) ? *kink++ : t1;
            const double middle = 0.5 * (a + b);
            const auto f = [this, middle](double ti, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
                derivative(ti, middle, x, dx, nullptr);
            };
            rk4Step(f, a, s, b - a, size(), m_k1, m_k2, m_k3, m_k4, m_tmp);
            a = b;
        }
    }
}

double CarStandardModel::midspan(const Eigen::VectorXd& s, int span) const {
    const int modes = m_bridge.modesPerSpan();
    return midspanDeflectionOf(s, span * modes, modes);
}

}  // namespace vrths
