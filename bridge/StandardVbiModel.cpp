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

void StandardVbiModel::Dynamics::evaluate(const double* x, const double* zw, const double* zwd, double* dx,
                                          double* Fw) const {
    // Written out (a handful of coordinates): no temporaries in the hot loop.
    for (int c = 0; c < coordinates; ++c) {
        double f = 0;
        for (int k = 0; k < coordinates; ++k) f -= C(c, k) * x[2 * k + 1] + K(c, k) * x[2 * k];
        for (int i = 0; i < wheelsets; ++i) f += Kw(c, i) * zw[i] + Cw(c, i) * zwd[i];
        dx[2 * c] = x[2 * c + 1];
        dx[2 * c + 1] = Minv[c] * f;
    }
    for (int i = 0; i < wheelsets; ++i) {
        double F = kw[i] * zw[i] + cw[i] * zwd[i];
        for (int k = 0; k < coordinates; ++k) F -= Kw(k, i) * x[2 * k] + Cw(k, i) * x[2 * k + 1];
        Fw[i] = F;
    }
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
    m_movingForce = Eigen::VectorXd::Constant(w, vbi.force);
    m_trainVehicle.assign(size_t(m_axles), -1);
    for (int a = 0, j = 0; a < m_axles && m_J > 0; ++a)
        if (!vbi.isPhysical(size_t(a))) m_trainVehicle[size_t(a)] = j++;
    for (auto* v : {&m_z, &m_dz, &m_ddz, &m_y, &m_yd, &m_b, &m_S}) v->resize(m_axles);
    for (auto* v : {&m_zw, &m_zwd, &m_Fw, &m_ap, &m_Sp}) v->resize(w);
    m_Phi = Eigen::MatrixXd::Zero(m_n, m_axles);
    m_X.resize(m_n, w);
    m_span.assign(size_t(m_axles), -1);
    m_qdd.resize(m_n);
    m_block.assign(size_t(bridge.numSpans()), Eigen::MatrixXd(bridge.modesPerSpan(), bridge.modesPerSpan()));
    m_ldlt.resize(size_t(bridge.numSpans()));
    m_loaded.assign(size_t(bridge.numSpans()), 0);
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
    bool specimenOn = false;
    for (int a = 0; a < m_axles; ++a) {
        const double d = m_vbi.axleOffsets[size_t(a)], x = front - d;
        double phiq = 0, phiqd = 0, dphiq = 0, dphiqd = 0, ddphiq = 0;
        if (m_span[size_t(a)] >= 0) m_Phi.col(a).segment(m_span[size_t(a)] * modes, modes).setZero();
        m_span[size_t(a)] = -1;
        if (const auto on = m_bridge.spanAt(spanFront - d)) {
            m_span[size_t(a)] = on->span;
            specimenOn = specimenOn || m_vbi.isPhysical(size_t(a));
            const double L = m_bridge.spanLength(on->span), local = x - m_bridge.spanStart(on->span);
            // sin(k th), cos(k th) by the recurrence f((k+1) th) = 2 cos(th) f(k th) - f((k-1) th)
            // (as ModalBridge): one sin and one cos per axle.
            const double th = M_PI * local / L, twoCos = 2 * std::cos(th);
            double sn = std::sin(th), cs = 0.5 * twoCos, snPrev = 0, csPrev = 1;
            for (int k = 1; k <= modes; ++k) {
                const int j = on->span * modes + k - 1;
                const double c = k * M_PI / L;
                m_Phi(j, a) = sn;
                phiq += sn * q[j], phiqd += sn * qd[j];
                dphiq += c * cs * q[j], dphiqd += c * cs * qd[j];
                ddphiq += -c * c * sn * q[j];
                const double snNext = twoCos * sn - snPrev, csNext = twoCos * cs - csPrev;
                snPrev = sn, sn = snNext, csPrev = cs, cs = csNext;
            }
        }
        m_y[a] = -phiq + m_z[a];
        m_yd[a] = -(phiqd + v * dphiq) + v * m_dz[a];
        m_b[a] = 2 * v * dphiqd + v * v * ddphiq;
    }

    // The specimen on its platens: R less its q'' part, S = G (W + F_w) + G diag(m_w) G (v^2 z'' - b).
    const int N = m_specimen.coordinates;
    m_zw.noalias() = m_G * m_y.segment(p, w);
    m_zwd.noalias() = m_G * m_yd.segment(p, w);
    m_specimen.evaluate(s.data() + 2 * n, m_zw.data(), m_zwd.data(), ds.data() + 2 * n, m_Fw.data());
    const bool vehicleLoad = m_vbi.load == LoadKind::QuarterVehicle;
    if (vehicleLoad) {
        m_Sp = m_vbi.gravity * m_specimen.weight + m_Fw;
        m_ap = v * v * m_ddz.segment(p, w) - m_b.segment(p, w);
        m_S.segment(p, w).noalias() = m_G * m_Sp;
        m_S.segment(p, w).noalias() += m_massTrack * m_ap;
    } else {
        m_S.segment(p, w) = m_movingForce;
    }

    // The train's other axles: constant loads, or numerical vehicles, each
    // numerical wheel's mass into its span's block.
    for (size_t span = 0; span < m_loaded.size(); ++span) m_loaded[span] = 0;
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
        double F = 0;
        m_train.evaluate(s.data() + o, m_y.data() + a, m_yd.data() + a, ds.data() + o, &F);
        trainCarbody = std::max(trainCarbody, std::abs(ds[o + 2 * M - 1]));
        m_S[a] = m_vbi.gravity * m_train.weight[0] + F + m_train.mass[0] * (v * v * m_ddz[a] - m_b[a]);
        const int span = m_span[size_t(a)];
        if (span < 0 || !(m_train.mass[0] > 0)) continue;
        Eigen::MatrixXd& A = m_block[size_t(span)];
        if (!m_loaded[size_t(span)]) {
            A = m_bridge.modalMass(span) * Eigen::MatrixXd::Identity(modes, modes);
            m_loaded[size_t(span)] = 1;
        }
        const auto ph = m_Phi.col(a).segment(span * modes, modes);
        A.noalias() += m_train.mass[0] * ph * ph.transpose();
    }

    // The bridge: (A0 + Phi_w C Phi_w^T) q'' = rhs, A0 the modal mass with
    // the numerical wheels (block diagonal: a dense LDL^T per loaded span),
    // C = G diag(m_w) G the specimen's wheel sets' (they may couple spans).
    Eigen::VectorXd& qdd = m_qdd;
    qdd = -m_modalDamping.cwiseProduct(qd) - m_modalStiffness.cwiseProduct(q);
    qdd.noalias() += m_Phi * m_S;
    for (size_t span = 0; span < m_loaded.size(); ++span)
        if (m_loaded[span]) m_ldlt[span].compute(m_block[span]);
    solveBlocks(qdd);
    if (specimenOn && m_specimenMassive) {
        // By the Woodbury identity, with X = A0^-1 Phi_w,
        // q'' = A0^-1 rhs - X (I + C Phi_w^T X)^-1 C Phi_w^T A0^-1 rhs: a
        // w x w solve. I + C Phi_w^T X (C >= 0) has the eigenvalues of
        // I + Y^1/2 C Y^1/2 >= 1 (Y = Phi_w^T X >= 0): never singular.
        const auto Pw = m_Phi.middleCols(p, w);
        m_X = Pw;
        for (int c = 0; c < w; ++c) solveBlocks(m_X.col(c));
        const Eigen::MatrixXd S = Eigen::MatrixXd::Identity(w, w) + m_massTrack * (Pw.transpose() * m_X);
        qdd -= m_X * S.partialPivLu().solve(m_massTrack * (Pw.transpose() * qdd));
    }
    ds.head(n) = qd;
    ds.segment(n, n) = qdd;

    if (out) {
        const Eigen::VectorXd ydd =
            -(m_Phi.middleCols(p, w).transpose() * qdd) - m_b.segment(p, w) + v * v * m_ddz.segment(p, w);
        const Eigen::VectorXd zwdd = m_G * ydd;
        const Eigen::VectorXd R = vehicleLoad
                                      ? Eigen::VectorXd(m_G * (m_vbi.gravity * m_specimen.weight + m_Fw +
                                                               m_specimen.mass.cwiseProduct(zwdd)))
                                      : m_movingForce;
        out->tableX.clear(), out->tableV.clear(), out->tableA.clear();
        for (int j = 0; j < m_tables; ++j) {
            const int first = m_description.wheelsetsOnTable(j).front();
            out->tableX.push_back(m_zw[first]);
            out->tableV.push_back(m_zwd[first]);
            out->tableA.push_back(zwdd[first]);
        }
        out->axleLoad.assign(R.data(), R.data() + w);
        out->axleTrack.assign(m_y.data() + p, m_y.data() + p + w);
        out->irregularity.assign(m_z.data() + p, m_z.data() + p + w);
        out->acceleration.resize(size_t(N));
        for (int c = 0; c < N; ++c) out->acceleration[size_t(c)] = ds[2 * n + 2 * c + 1];
        out->trainCarbodyAccMax = trainCarbody;
    }
}

void StandardVbiModel::solveBlocks(Eigen::Ref<Eigen::VectorXd> x) const {
    const int modes = m_bridge.modesPerSpan();
    for (int span = 0; span < m_bridge.numSpans(); ++span) {
        auto xs = x.segment(span * modes, modes);
        if (m_loaded[size_t(span)])
            xs = m_ldlt[size_t(span)].solve(xs);
        else
            xs /= m_bridge.modalMass(span);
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
