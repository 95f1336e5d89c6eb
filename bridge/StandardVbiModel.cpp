#include "StandardVbiModel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "Midspan.h"
#include "SupportPassage.h"
#include "models/Rk4.h"

namespace vrths {

namespace {

/// The description of the numerical vehicles' chain (VbiParams::trainVehicle).
SpecimenDescription trainDescription(const VbiParams& vbi) {
    if (vbi.train != TrainKind::Vehicles) return {};
    PlantParams p;
    p.specimen = SpecimenKind::Quarter;
    p.vehicle = vbi.trainVehicle;
    return describeSpecimen(p);
}

}  // namespace

StandardVbiModel::Dynamics::Dynamics(const SpecimenDescription& d)
    : coordinates(d.numCoordinates()), wheelsets(d.numWheelsets()) {
    const SpecimenMatrices m = specimenMatrices(d);
    Minv = m.M.diagonal().cwiseInverse();
    K = m.K, C = m.C, Kw = m.Kw, Cw = m.Cw;
    kw = cw = weight = mass = Eigen::VectorXd::Zero(wheelsets);
    for (const SpecimenElement& e : d.elements) {
        if (e.upper.onWheelset())
            throw std::invalid_argument("StandardVbiModel: an element's upper point is a wheel set");
        if (e.lower.onWheelset()) kw[e.lower.wheelset] += e.stiffness, cw[e.lower.wheelset] += e.damping;
    }
    for (int i = 0; i < wheelsets; ++i)
        weight[i] = d.wheelsets[size_t(i)].weight, mass[i] = d.wheelsets[size_t(i)].mass;
}

StandardVbiModel::StandardVbiModel(const ModalBridge& bridge, const VbiParams& vbi,
                                   const TrackIrregularity& irregularity, const PlantParams& plant)
    : m_bridge(bridge),
      m_vbi(vbi),
      m_n(bridge.numModes()),
      m_tables(plant.numTables()),
      m_axles(int(vbi.axleOffsets.size())),
      m_J(vbi.numTrainVehicles()),
      m_description(describeSpecimen(plant)),
      m_specimen(m_description),
      m_train(trainDescription(vbi)),
      m_axleIrregularity(irregularity, vbi.axleOffsets),
      m_profileFront(NAN) {
    const int w = m_specimen.wheelsets;
    if (w == 0 || w != vbi.physicalAxles || vbi.physicalAxle + w > m_axles)
        throw std::invalid_argument(
            "StandardVbiModel: the specimen's wheel sets are not the run's physical axles");
    m_G = Eigen::MatrixXd::Zero(w, w);
    for (int j = 0; j < m_tables; ++j) {
        const std::vector<int> on = m_description.wheelsetsOnTable(j);
        for (int a : on)
            for (int b : on) m_G(a, b) = 1.0 / double(on.size());
    }
    m_massTrack = m_G * m_specimen.mass.asDiagonal() * m_G;
    m_specimenMassive = vbi.load == LoadKind::QuarterVehicle && m_specimen.mass.maxCoeff() > 0;
    m_movingForce = w == 1 ? Eigen::VectorXd::Constant(1, vbi.force)
                           : Eigen::VectorXd(m_G * (vbi.gravity * m_specimen.weight));
    m_trainVehicle.assign(size_t(m_axles), -1);
    for (int a = 0, j = 0; a < m_axles && m_J > 0; ++a)
        if (!vbi.isPhysical(size_t(a))) m_trainVehicle[size_t(a)] = j++;
    for (auto* v : {&m_z, &m_dz, &m_ddz, &m_y, &m_yd, &m_b, &m_S}) v->resize(m_axles);
    m_Phi.resize(m_n, m_axles);
    m_qdd.resize(m_n);
    for (auto* v : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp}) v->resize(size());
    m_kinks = supportPassageTimes(bridge, vbi);
    m_modalMass.resize(m_n), m_modalDamping.resize(m_n), m_modalStiffness.resize(m_n);
    const int modes = bridge.modesPerSpan();
    for (int span = 0; span < bridge.numSpans(); ++span)
        for (int k = 1; k <= modes; ++k) {
            const int j = span * modes + k - 1;
            const double om = bridge.naturalFrequency(span, k), md = bridge.modalMass(span);
            m_modalMass[j] = md;
            m_modalDamping[j] = 2 * bridge.params().dampingRatio * om * md;
            m_modalStiffness[j] = om * om * md;
        }
}

void StandardVbiModel::derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                                  Outputs* out) const {
    derivative(t, t, s, ds, out);
}

void StandardVbiModel::derivative(double t, double spanTime, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                                  Outputs* out) const {
    using Strided = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>>;
    using StridedOut = Eigen::Map<Eigen::VectorXd, 0, Eigen::InnerStride<2>>;
    const int n = m_n, modes = m_bridge.modesPerSpan(), w = m_specimen.wheelsets, p = m_vbi.physicalAxle;
    const double v = m_vbi.speed;
    const auto q = s.head(n), qd = s.segment(n, n);

    // Every axle on the track (header comment): phi_a, y_a, y_a', b_a. RK4
    // evaluates each substep's middle twice and its end again as the next
    // one's start: the profile of the last front position is kept.
    const double front = m_vbi.frontAt(t), spanFront = m_vbi.frontAt(spanTime);
    if (!(front == m_profileFront)) {
        m_axleIrregularity.profile(front, m_z, m_dz, m_ddz);  // zeros without an irregularity
        m_profileFront = front;
    }
    m_Phi.setZero();
    std::vector<int>& massive = m_massive;  // the axles with a wheel mass on the bridge
    massive.clear();
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    for (int a = 0; a < m_axles; ++a) {
        const double d = m_vbi.axleOffsets[size_t(a)], x = front - d;
        double phiq = 0, phiqd = 0, dphiq = 0, dphiqd = 0, ddphiq = 0;
        if (const auto on = m_bridge.spanAt(spanFront - d)) {
            const double L = m_bridge.spanLength(on->span), local = x - m_bridge.spanStart(on->span);
            for (int k = 1; k <= modes; ++k) {
                const int j = on->span * modes + k - 1;
                const double c = k * M_PI / L, sn = std::sin(c * local), cs = std::cos(c * local);
                m_Phi(j, a) = sn;
                phiq += sn * q[j], phiqd += sn * qd[j];
                dphiq += c * cs * q[j], dphiqd += c * cs * qd[j];
                ddphiq += -c * c * sn * q[j];
            }
            const int veh = m_trainVehicle[size_t(a)];
            if (veh >= 0 ? m_train.mass[0] > 0 : (m_specimenMassive && m_vbi.isPhysical(size_t(a))))
                massive.push_back(a);
        }
        m_y[a] = -phiq + m_z[a];
        m_yd[a] = -(phiqd + v * dphiq) + v * m_dz[a];
        m_b[a] = 2 * v * dphiqd + v * v * ddphiq;
    }

    // The specimen on its platens.
    const int N = m_specimen.coordinates;
    const Strided qv(s.data() + 2 * n, N), qvd(s.data() + 2 * n + 1, N);
    const Eigen::VectorXd zw = m_G * m_y.segment(p, w), zwd = m_G * m_yd.segment(p, w);
    const Eigen::VectorXd qvdd = m_specimen.Minv.cwiseProduct(-m_specimen.C * qvd - m_specimen.K * qv +
                                                              m_specimen.Kw * zw + m_specimen.Cw * zwd);
    StridedOut(ds.data() + 2 * n, N) = qvd;
    StridedOut(ds.data() + 2 * n + 1, N) = qvdd;
    const Eigen::VectorXd Fw = m_specimen.kw.cwiseProduct(zw) - m_specimen.Kw.transpose() * qv +
                               m_specimen.cw.cwiseProduct(zwd) - m_specimen.Cw.transpose() * qvd;
    const Eigen::VectorXd Wp = m_vbi.gravity * m_specimen.weight;
    const Eigen::VectorXd ap = v * v * m_ddz.segment(p, w) - m_b.segment(p, w);
    m_S.segment(p, w) = vehicleLoad ? Eigen::VectorXd(m_G * (Wp + Fw) + m_massTrack * ap) : m_movingForce;

    // The train's other axles: constant loads, or numerical vehicles.
    const int M = m_train.coordinates;
    double trainCarbody = 0;
    for (int a = 0; a < m_axles; ++a) {
        if (m_vbi.isPhysical(size_t(a))) continue;
        const int j = m_trainVehicle[size_t(a)];
        if (j < 0) {
            m_S[a] = m_vbi.train == TrainKind::Constant ? m_vbi.axleLoad : 0.0;
            continue;
        }
        const int o = 2 * n + 2 * N + 2 * M * j;
        const Strided x(s.data() + o, M), xd(s.data() + o + 1, M);
        const double yw = m_y[a], ywd = m_yd[a];
        StridedOut(ds.data() + o, M) = xd;
        StridedOut xdd(ds.data() + o + 1, M);
        xdd = m_train.Minv.cwiseProduct(-m_train.C * xd - m_train.K * x + m_train.Kw.col(0) * yw +
                                        m_train.Cw.col(0) * ywd);
        trainCarbody = std::max(trainCarbody, std::abs(xdd[M - 1]));
        const double F =
            m_train.kw[0] * yw - m_train.Kw.col(0).dot(x) + m_train.cw[0] * ywd - m_train.Cw.col(0).dot(xd);
        m_S[a] = m_vbi.gravity * m_train.weight[0] + F + m_train.mass[0] * (v * v * m_ddz[a] - m_b[a]);
    }

    // The bridge: (M_b + Phi C_w Phi^T) q'' = rhs.
    Eigen::VectorXd& qdd = m_qdd;
    qdd = (-m_modalDamping.cwiseProduct(qd) - m_modalStiffness.cwiseProduct(q) + m_Phi * m_S)
              .cwiseQuotient(m_modalMass);
    if (const int k = int(massive.size()); k > 0) {
        // (D + P C P^T) q'' = rhs with D the diagonal modal mass, P the
        // massive axles' phi and C their masses on the track: by the
        // Woodbury identity q'' = D^-1 rhs - D^-1 P (I + C P^T D^-1 P)^-1 C P^T D^-1 rhs,
        // a k x k solve instead of an n x n one. I + C P^T D^-1 P (C >= 0)
        // has the eigenvalues of I + X^1/2 C X^1/2 >= 1: never singular.
        m_P.resize(n, k), m_Cm.setZero(k, k);
        for (int c = 0; c < k; ++c) {
            const int a = massive[size_t(c)];
            m_P.col(c) = m_Phi.col(a);
            for (int r = 0; r < k; ++r) {
                const int b = massive[size_t(r)];
                if (m_vbi.isPhysical(size_t(a)) && m_vbi.isPhysical(size_t(b)))
                    m_Cm(r, c) = m_massTrack(b - p, a - p);
                else if (a == b)
                    m_Cm(r, c) = m_train.mass[0];
            }
        }
        const Eigen::MatrixXd DP = m_modalMass.cwiseInverse().asDiagonal() * m_P;
        const Eigen::MatrixXd S = Eigen::MatrixXd::Identity(k, k) + m_Cm * (m_P.transpose() * DP);
        qdd -= DP * S.partialPivLu().solve(m_Cm * (m_P.transpose() * qdd));
    }
    ds.head(n) = qd;
    ds.segment(n, n) = qdd;

    if (out) {
        const Eigen::VectorXd ydd =
            -(m_Phi.middleCols(p, w).transpose() * qdd) - m_b.segment(p, w) + v * v * m_ddz.segment(p, w);
        const Eigen::VectorXd zwdd = m_G * ydd;
        const Eigen::VectorXd R = vehicleLoad
                                      ? Eigen::VectorXd(m_G * (Wp + Fw + m_specimen.mass.cwiseProduct(zwdd)))
                                      : m_movingForce;
        out->tableX.clear(), out->tableV.clear(), out->tableA.clear();
        for (int j = 0; j < m_tables; ++j) {
            const int first = m_description.wheelsetsOnTable(j).front();
            out->tableX.push_back(zw[first]);
            out->tableV.push_back(zwd[first]);
            out->tableA.push_back(zwdd[first]);
        }
        out->axleLoad.assign(R.data(), R.data() + w);
        out->axleTrack.assign(m_y.data() + p, m_y.data() + p + w);
        out->irregularity.assign(m_z.data() + p, m_z.data() + p + w);
        out->acceleration.assign(qvdd.data(), qvdd.data() + N);
        out->trainCarbodyAccMax = trainCarbody;
    }
}

void StandardVbiModel::advance(double t, Eigen::VectorXd& s, double h, long substeps) {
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

double StandardVbiModel::midspan(const Eigen::VectorXd& s, int span) const {
    const int modes = m_bridge.modesPerSpan();
    return midspanDeflectionOf(s, span * modes, modes);
}

}  // namespace vrths
