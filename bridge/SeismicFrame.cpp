#include "SeismicFrame.h"

#include <stdexcept>

#include "models/Zoh.h"

namespace vrths {

SeismicFrame::SeismicFrame(const Eigen::MatrixXd& Mm, const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                           const Eigen::MatrixXd& Mg, double Ts)
    : m_n(Mm.rows()) {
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

}  // namespace vrths
