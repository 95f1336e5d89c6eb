#include "StandardVbiModel.h"

#include <cmath>

namespace vrths {

StandardVbiModel::StandardVbiModel(const ModalBridge& bridge, const VbiParams& vbi,
                                   const TrackIrregularity& irregularity, const PlantParams& plant)
    : m_bridge(bridge), m_vbi(vbi), m_irregularity(irregularity), m_plant(plant),
      m_n(bridge.numModes()), m_N(plant.numMasses()) {
    for (auto* v : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) v->resize(size());
    for (auto* v : {&m_phi, &m_dphi, &m_ddphi}) v->resize(m_n);
}

void StandardVbiModel::derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds, Outputs* out) const {
    const int n = m_n, N = m_N, modes = m_bridge.modesPerSpan();
    const double v = m_vbi.speed, xv = m_vbi.positionAt(t);
    const auto q = s.head(n), qd = s.segment(n, n);

    // Mode shapes and their x-derivatives under the wheel (zero off the span).
    Eigen::VectorXd& phi = m_phi;
    Eigen::VectorXd& dphi = m_dphi;
    Eigen::VectorXd& ddphi = m_ddphi;
    phi.setZero(); dphi.setZero(); ddphi.setZero();
    const auto on = m_bridge.spanAt(xv);
    if (on) {
        const double L = m_bridge.spanLength(on->span);
        for (int k = 1; k <= modes; ++k) {
            const int j = on->span * modes + k - 1;
            const double a = k * M_PI / L;
            phi[j] = std::sin(a * on->x);
            dphi[j] = a * std::cos(a * on->x);
            ddphi[j] = -a * a * std::sin(a * on->x);
        }
    }
    double z = 0, dz = 0, ddz = 0;
    if (m_irregularity.active()) m_irregularity.profile(xv, z, dz, ddz);

    // Wheel set on the track (upward).
    const double xw = -phi.dot(q) + z;
    const double vw = -(phi.dot(qd) + v * dphi.dot(q)) + v * dz;
    const double b = 2 * v * dphi.dot(qd) + v * v * ddphi.dot(q);

    // Vehicle chain: suspension i below mass i, lower body the wheel for i = 0.
    const auto& veh = m_plant.vehicle;
    double F1 = 0;
    for (int i = 0; i < N; ++i) {
        const double xl = i == 0 ? xw : s[2 * n + 2 * (i - 1)], vl = i == 0 ? vw : s[2 * n + 2 * (i - 1) + 1];
        const double F = veh.stiffnesses[size_t(i)] * (xl - s[2 * n + 2 * i]) +
                         veh.dampings[size_t(i)] * (vl - s[2 * n + 2 * i + 1]);
        if (i == 0) F1 = F;
        else ds[2 * n + 2 * (i - 1) + 1] -= F / veh.masses[size_t(i - 1)];
        ds[2 * n + 2 * i] = s[2 * n + 2 * i + 1];
        ds[2 * n + 2 * i + 1] = F / veh.masses[size_t(i)];
    }

    // Bridge: (M + m_w phi phi^T) q'' = -C q' - K q + phi S, solved directly.
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    const double mw = vehicleLoad ? veh.wheelMass : 0.0;
    double totalMass = veh.wheelMass;
    for (int i = 0; i < N; ++i) totalMass += veh.masses[size_t(i)];
    const double S = vehicleLoad ? totalMass * m_vbi.gravity + F1 + mw * (v * v * ddz - b) : m_vbi.force;
    Eigen::VectorXd rhs(n);
    for (int span = 0; span < m_bridge.numSpans(); ++span)
        for (int k = 1; k <= modes; ++k) {
            const int j = span * modes + k - 1;
            const double w = m_bridge.naturalFrequency(span, k), Mj = m_bridge.modalMass(span);
            rhs[j] = -2 * m_bridge.params().dampingRatio * w * Mj * qd[j] - w * w * Mj * q[j] + phi[j] * S;
        }
    // The full train's other axles: constant loads at their positions (VbiParams.h).
    m_vbi.forEachTrainLoad(t, [&](double x, double F) { m_bridge.addModalLoad(F, x, rhs); });
    // Unloaded spans: diagonal M. The loaded span's block (M_s I + m_w phi_s
    // phi_s^T) q_s'' = rhs_s by a dense LDL^T solve (independent of the
    // Sherman-Morrison update the Simbody element uses).
    Eigen::VectorXd qdd(n);
    for (int span = 0; span < m_bridge.numSpans(); ++span)
        qdd.segment(span * modes, modes) = rhs.segment(span * modes, modes) / m_bridge.modalMass(span);
    if (on) {
        const auto ph = phi.segment(on->span * modes, modes);
        const Eigen::MatrixXd A = m_bridge.modalMass(on->span) * Eigen::MatrixXd::Identity(modes, modes) +
                                  mw * ph * ph.transpose();
        qdd.segment(on->span * modes, modes) = A.ldlt().solve(rhs.segment(on->span * modes, modes));
    }
    ds.head(n) = qd;
    ds.segment(n, n) = qdd;

    if (out) {
        out->wheelX = xw;
        out->wheelV = vw;
        out->wheelA = -(phi.dot(qdd) + b) + v * v * ddz;
        out->contactForce = vehicleLoad ? totalMass * m_vbi.gravity + F1 + mw * out->wheelA : m_vbi.force;
        out->irregularity = z;
    }
}

void StandardVbiModel::advance(double t, Eigen::VectorXd& s, double h, long substeps) {
    const double dt = h / double(substeps);
    for (long i = 0; i < substeps; ++i) {
        const double ti = t + double(i) * dt;
        derivative(ti, s, m_k1);
        m_tmp = s + 0.5 * dt * m_k1;
        derivative(ti + 0.5 * dt, m_tmp, m_k2);
        m_tmp = s + 0.5 * dt * m_k2;
        derivative(ti + 0.5 * dt, m_tmp, m_k3);
        m_tmp = s + dt * m_k3;
        derivative(ti + dt, m_tmp, m_k4);
        s += (dt / 6.0) * (m_k1 + 2 * m_k2 + 2 * m_k3 + m_k4);
    }
}

double StandardVbiModel::midspan(const Eigen::VectorXd& s, int span) const {
    const int modes = m_bridge.modesPerSpan();
    double w = 0;
    for (int k = 1; k <= modes; ++k) w += std::sin(k * M_PI / 2) * s[span * modes + k - 1];
    return w;
}

}  // namespace vrths
