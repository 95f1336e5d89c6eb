#include "StandardVbiModel.h"

#include <algorithm>
#include <cmath>

#include "Midspan.h"
#include "QuarterVehicleChain.h"
#include "models/Rk4.h"

namespace vrths {

StandardVbiModel::StandardVbiModel(const ModalBridge& bridge, const VbiParams& vbi,
                                   const TrackIrregularity& irregularity, const PlantParams& plant)
    : m_bridge(bridge),
      m_vbi(vbi),
      m_irregularity(irregularity),
      m_plant(plant),
      m_n(bridge.numModes()),
      m_N(plant.numMasses()),
      m_trainMasses(int(vbi.trainVehicle.masses.size())),
      m_trainIrregularity(irregularity, vbi.trainVehicleOffsets()) {
    for (auto* v : {&m_trainZ, &m_trainDz, &m_trainDdz}) *v = Eigen::VectorXd::Zero(vbi.numTrainVehicles());
    for (auto* v : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) v->resize(size());
    m_phi.resize(m_n);
    m_trainPhi.resize(m_n, m_vbi.numTrainVehicles());
}

void StandardVbiModel::derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                                  Outputs* out) const {
    const int n = m_n, N = m_N, modes = m_bridge.modesPerSpan(), spans = m_bridge.numSpans();
    const double v = m_vbi.speed, xv = m_vbi.positionAt(t);
    const auto q = s.head(n), qd = s.segment(n, n);

    // A wheel rigidly on the track at x: its mode shapes phi (zero off its
    // span), displacement, velocity, b = sum_j (2 v phi_j' q_j' + v^2 phi_j'' q_j)
    // and the irregularity (given, or from the profile when prof is null);
    // returns its span (-1 off the bridge).
    struct Wheel {
        double x = 0, v = 0, b = 0, z = 0, ddz = 0;
        int span = -1;
    };
    auto onTrack = [&](double x, Eigen::Ref<Eigen::VectorXd> phi, const double* prof) {
        Wheel w;
        phi.setZero();
        double dz = 0, phiq = 0, phiqd = 0, dphiq = 0, dphiqd = 0, ddphiq = 0;
        if (const auto on = m_bridge.spanAt(x)) {
            w.span = on->span;
            const double L = m_bridge.spanLength(on->span);
            for (int k = 1; k <= modes; ++k) {
                const int j = on->span * modes + k - 1;
                const double a = k * M_PI / L, sn = std::sin(a * on->x), cs = std::cos(a * on->x);
                phi[j] = sn;
                phiq += sn * q[j];
                phiqd += sn * qd[j];
                dphiq += a * cs * q[j];
                dphiqd += a * cs * qd[j];
                ddphiq += -a * a * sn * q[j];
            }
        }
        if (prof)
            w.z = prof[0], dz = prof[1], w.ddz = prof[2];
        else if (m_irregularity.active())
            m_irregularity.profile(x, w.z, dz, w.ddz);
        w.x = -phiq + w.z;
        w.v = -(phiqd + v * dphiq) + v * dz;
        w.b = 2 * v * dphiqd + v * v * ddphiq;
        return w;
    };
    // A vehicle chain whose masses start at s[offset] on the wheel (x_w, x_w')
    // (written here, not QuarterVehicleChain's, which the RTHS substructure
    // and the Simbody standard model use: this model is their independent check):
    // suspension i below mass i, lower body the wheel for i = 0. Returns the
    // primary suspension force.
    auto chain = [&](const VehicleParams& veh, int masses, int offset, double xw, double vw) {
        double F1 = 0;
        for (int i = 0; i < masses; ++i) {
            const int o = offset + 2 * i;
            const double xl = i == 0 ? xw : s[o - 2], vl = i == 0 ? vw : s[o - 1];
            const double F =
                veh.stiffnesses[size_t(i)] * (xl - s[o]) + veh.dampings[size_t(i)] * (vl - s[o + 1]);
            if (i == 0)
                F1 = F;
            else
                ds[o - 1] -= F / veh.masses[size_t(i - 1)];
            ds[o] = s[o + 1];
            ds[o + 1] = F / veh.masses[size_t(i)];
        }
        return F1;
    };

    // The physical vehicle's wheel set on the track (upward).
    Eigen::VectorXd& phi = m_phi;
    const Wheel wp = onTrack(xv, phi, nullptr);
    const auto& veh = m_plant.vehicle;
    const double F1 = chain(veh, N, 2 * n, wp.x, wp.v);

    // Bridge: (M + sum m_w phi phi^T) q'' = -C q' - K q + sum phi S, solved directly.
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    const double mw = vehicleLoad ? veh.wheelMass : 0.0;
    double totalMass = veh.wheelMass;
    for (int i = 0; i < N; ++i) totalMass += veh.masses[size_t(i)];
    const double S =
        vehicleLoad ? totalMass * m_vbi.gravity + F1 + mw * (v * v * wp.ddz - wp.b) : m_vbi.force;
    Eigen::VectorXd rhs(n);
    for (int span = 0; span < spans; ++span)
        for (int k = 1; k <= modes; ++k) {
            const int j = span * modes + k - 1;
            const double w = m_bridge.naturalFrequency(span, k), Mj = m_bridge.modalMass(span);
            rhs[j] = -2 * m_bridge.params().dampingRatio * w * Mj * qd[j] - w * w * Mj * q[j] + phi[j] * S;
        }
    // The full train's other axles: constant loads at their positions (VbiParams.h).
    m_vbi.forEachTrainLoad(t, [&](double x, double F) { m_bridge.addModalLoad(F, x, rhs); });
    // ... or numerical quarter vehicles, each wheel on the track under it.
    const VehicleParams& tv = m_vbi.trainVehicle;
    const int J = m_vbi.numTrainVehicles(), M = m_trainMasses;
    std::vector<int> trainSpan(size_t(J), -1);
    double trainCarbody = 0;
    if (J > 0) {
        const double trainWeight = vehicleTotalMass(tv) * m_vbi.gravity;
        m_trainIrregularity.profile(m_vbi.frontAt(t), m_trainZ, m_trainDz, m_trainDdz);
        m_vbi.forEachTrainVehicle(t, [&](int j, double x) {
            const double prof[3] = {m_trainZ[j], m_trainDz[j], m_trainDdz[j]};
            const Wheel w = onTrack(x, m_trainPhi.col(j), prof);
            const int offset = 2 * n + 2 * N + 2 * M * j;
            const double Fj = chain(tv, M, offset, w.x, w.v);
            trainCarbody = std::max(trainCarbody, std::abs(ds[offset + 2 * M - 1]));
            rhs += m_trainPhi.col(j) * (trainWeight + Fj + tv.wheelMass * (v * v * w.ddz - w.b));
            trainSpan[size_t(j)] = w.span;
        });
    }
    // Unloaded spans: diagonal M. A span carrying wheels: its block
    // (M_s I + sum m_w phi_s phi_s^T) q_s'' = rhs_s by a dense LDL^T solve
    // (independent of the capacitance-matrix update the Simbody element uses).
    Eigen::VectorXd qdd(n);
    for (int span = 0; span < spans; ++span) {
        const auto r = rhs.segment(span * modes, modes);
        const bool physicalOn = wp.span == span && mw > 0;
        const bool trainOn =
            tv.wheelMass > 0 && std::find(trainSpan.begin(), trainSpan.end(), span) != trainSpan.end();
        if (!physicalOn && !trainOn) {
            qdd.segment(span * modes, modes) = r / m_bridge.modalMass(span);
            continue;
        }
        Eigen::MatrixXd A = m_bridge.modalMass(span) * Eigen::MatrixXd::Identity(modes, modes);
        if (physicalOn) {
            const auto ph = phi.segment(span * modes, modes);
            A += mw * ph * ph.transpose();
        }
        for (int j = 0; j < J && trainOn; ++j)
            if (trainSpan[size_t(j)] == span) {
                const auto ph = m_trainPhi.col(j).segment(span * modes, modes);
                A += tv.wheelMass * ph * ph.transpose();
            }
        qdd.segment(span * modes, modes) = A.ldlt().solve(r);
    }
    ds.head(n) = qd;
    ds.segment(n, n) = qdd;

    if (out) {
        out->wheelX = wp.x;
        out->wheelV = wp.v;
        out->wheelA = -(phi.dot(qdd) + wp.b) + v * v * wp.ddz;
        out->contactForce = vehicleLoad ? totalMass * m_vbi.gravity + F1 + mw * out->wheelA : m_vbi.force;
        out->irregularity = wp.z;
        out->trainCarbodyAccMax = trainCarbody;
    }
}

void StandardVbiModel::advance(double t, Eigen::VectorXd& s, double h, long substeps) {
    const auto f = [this](double ti, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
        derivative(ti, x, dx);
    };
    rk4Advance(f, t, s, h, substeps, size(), m_k1, m_k2, m_k3, m_k4, m_tmp);
}

double StandardVbiModel::midspan(const Eigen::VectorXd& s, int span) const {
    const int modes = m_bridge.modesPerSpan();
    return midspanDeflectionOf(s, span * modes, modes);
}

}  // namespace vrths
