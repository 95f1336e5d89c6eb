#include "SeismicFrame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/Rk4.h"
#include "models/Zoh.h"

namespace vrths {

SeismicFrame::SeismicFrame(const Eigen::MatrixXd& Mm, const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                           const Eigen::MatrixXd& Mg, double Ts)
    : m_n(Mm.rows()), m_Ts(Ts) {
    if (!(Ts > 0)) throw std::invalid_argument("SeismicFrame: the sample period must be positive");
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Mm);
    if (!lu.isInvertible()) throw std::invalid_argument("SeismicFrame: the mass matrix is singular");
    const Eigen::Index n = m_n;
    m_A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    m_A.topRightCorner(n, n).setIdentity();
    m_A.bottomLeftCorner(n, n) = -lu.solve(K);
    m_A.bottomRightCorner(n, n) = -lu.solve(C);
    m_B = Eigen::MatrixXd::Zero(2 * n, 2);
    m_B.bottomRows(n).col(0) = -lu.solve(Mg * Eigen::VectorXd::Ones(n));
    m_B.bottomRows(n).col(1) = -lu.solve(Eigen::VectorXd::Unit(n, 0));
    std::tie(m_Phi, m_Gamma) = zohDiscretize(m_A, m_B, Ts);
    m_z = Eigen::VectorXd::Zero(2 * n);
    m_k1 = m_k2 = m_k3 = m_k4 = m_tmp = m_z;
}

SeismicFrame SeismicFrame::reference(const FramePartition& p, double Ts) {
    return SeismicFrame(p.whole.M, p.whole.C, p.whole.K, p.whole.M, Ts);
}

SeismicFrame SeismicFrame::numerical(const FramePartition& p, double Ts) {
    return SeismicFrame(p.numerical.M, p.numerical.C, p.numerical.K, p.whole.M, Ts);
}

void SeismicFrame::step(double groundAcceleration, double force) {
    m_z = m_Phi * m_z + m_Gamma * Eigen::Vector2d(groundAcceleration, force);
}

void SeismicFrame::stepRk4(const GroundMotion& ground, double t, double force) {
    const auto f = [&](double time, const Eigen::VectorXd& z, Eigen::VectorXd& dz) {
        dz.noalias() = m_A * z;
        dz += m_B * Eigen::Vector2d(ground.at(time), force);
    };
    rk4Step(f, t, m_z, m_Ts, int(m_z.size()), m_k1, m_k2, m_k3, m_k4, m_tmp);
}

void SeismicFrame::setState(const Eigen::VectorXd& x, const Eigen::VectorXd& v) { m_z << x, v; }

Eigen::VectorXd SeismicFrame::acceleration(double groundAcceleration, double force) const {
    return (m_A * m_z + m_B * Eigen::Vector2d(groundAcceleration, force)).tail(m_n);
}

double idealSpecimenForce(const SeismicFrame& numerical, const PhysicalPart& part,
                          double groundAcceleration) {
    // x1''(f) = a0 + b f, so f = k x1 + c v1 + m x1''(f) is solved for f.
    const double a0 = numerical.acceleration(groundAcceleration, 0.0)[0];
    const double b = numerical.accelerationPerForce()[0];
    const double x1 = numerical.displacement()[0], v1 = numerical.velocity()[0];
    return (part.stiffness * x1 + part.damping() * v1 + part.mass * a0) / (1 - part.mass * b);
}

double DifferenceForce::operator()(double x) {
    const double v = m_started ? (x - m_x1) / m_Ts : 0.0, a = m_started ? (v - m_v1) / m_Ts : 0.0;
    m_started = true;
    m_x1 = x;
    m_v1 = v;
    return m_part.stiffness * x + m_part.damping() * v + m_part.mass * a;
}

double Converter::operator()(double v) const {
    if (step > 0) v = std::round(v / step) * step;
    if (limit > 0) v = std::clamp(v, -limit, limit);
    return v;
}

SeismicSubstructure::SeismicSubstructure(const FramePartition& partition, GroundMotion ground, double Ts,
                                         int forceDelay)
    : SeismicSubstructure(partition, std::move(ground), Ts, Options{forceDelay, false, false, {}}) {}

SeismicSubstructure::SeismicSubstructure(const FramePartition& partition, GroundMotion ground, double Ts,
                                         const Options& options)
    : m_sub(SeismicFrame::numerical(partition, Ts)),
      m_ref(SeismicFrame::reference(partition, Ts)),
      m_ground(std::move(ground)),
      m_Ts(Ts),
      m_options(options),
      m_difference(options.part, Ts) {
    if (options.forceDelay != 0 && options.forceDelay != 1)
        throw std::invalid_argument("SeismicSubstructure: the force's delay is 0 or 1 samples");
    if (m_sub.floors() < 3)
        throw std::invalid_argument("SeismicSubstructure: the criteria need three floors");
    m_names = {"a_g", "f_frame"};
    for (const char* frame : {"x_n_", "x_ref_"})
        for (Eigen::Index i = 1; i <= m_sub.floors(); ++i) m_names.push_back(frame + std::to_string(i));
    m_values.assign(m_names.size(), 0.0);
    m_peaks.assign(m_names.size() - 2, 0.0);
}

std::vector<std::pair<std::string, double>> SeismicSubstructure::signals() const {
    std::vector<std::pair<std::string, double>> s;
    for (size_t i = 0; i < m_names.size(); ++i) s.push_back({m_names[i], m_values[i]});
    return s;
}

void SeismicSubstructure::signalValues(double* out, size_t n) const {
    std::copy(m_values.begin(), m_values.begin() + long(std::min(n, m_values.size())), out);
}

double SeismicSubstructure::reference(long k, double, const Measurement& y) {
    // a_g at k T_s, as the ideal run takes it (the loop's t_k is the same sample).
    const double t = double(k) * m_Ts, ag = m_ground.at(t);
    const double measured = m_options.differenceForce ? m_difference(y.x_table) : y.F_actuator;
    const double force = m_options.forceDelay == 0 ? measured : m_lastForce;
    m_lastForce = measured;
    const Eigen::Index n = m_sub.floors();
    const Eigen::VectorXd x = m_sub.displacement(), r = m_ref.displacement();
    m_values[0] = ag;
    m_values[1] = force;
    for (Eigen::Index i = 0; i < n; ++i) {
        m_values[size_t(2 + i)] = x[i];
        m_values[size_t(2 + n + i)] = r[i];
    }
    for (size_t i = 0; i < m_peaks.size(); ++i) m_peaks[i] = std::max(m_peaks[i], std::abs(m_values[2 + i]));
    m_xm.push_back(y.x_table);
    for (size_t i = 0; i < 3; ++i) {
        m_xn[i].push_back(x[Eigen::Index(i)]);
        m_xr[i].push_back(r[Eigen::Index(i)]);
    }
    if (m_options.rk4) {
        m_sub.stepRk4(m_ground, t, force);
        m_ref.stepRk4(m_ground, t, 0);
    } else {
        m_sub.step(ag, force);
        m_ref.step(ag, 0);
    }
    return x[0];
}

}  // namespace vrths
