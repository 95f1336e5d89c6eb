#include "KalmanFilter.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vrths {

namespace {

/// One step of the Riccati recursion of the prediction covariance.
Eigen::Matrix3d riccatiStep(const DiscreteModel& m, const Eigen::MatrixXd& C, const Eigen::MatrixXd& R,
                            const Eigen::Matrix3d& Q, const Eigen::Matrix3d& P) {
    const Eigen::MatrixXd S = C * P * C.transpose() + R;
    const Eigen::MatrixXd PCt = P * C.transpose();
    const Eigen::Matrix3d Pf = P - PCt * S.ldlt().solve(PCt.transpose());  // P[k|k]
    Eigen::Matrix3d next = m.Phi * Pf * m.Phi.transpose() + Q;
    return 0.5 * (next + next.transpose());  // keep it symmetric
}

/// Largest change between P and next relative to sqrt(P_ii P_jj): the
/// states differ by many orders of magnitude (m vs m/s^2), so a plain
/// matrix norm would judge only the acceleration entries.
double scaledDifference(const Eigen::Matrix3d& next, const Eigen::Matrix3d& P) {
    const Eigen::Vector3d s = next.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    return (s.asDiagonal() * (next - P) * s.asDiagonal()).cwiseAbs().maxCoeff();
}

}  // namespace

KalmanDesign designSteadyStateKalman(const DiscreteModel& model, const Eigen::MatrixXd& C,
                                     const Eigen::MatrixXd& R, double inputNoiseVariance, int maxIterations) {
    if (C.cols() != 3 || R.rows() != C.rows() || R.cols() != C.rows())
        throw std::invalid_argument("designSteadyStateKalman: C must be p x 3 and R p x p");
    KalmanDesign d;
    d.C = C;
    d.R = R;
    d.Q = inputNoiseVariance * model.Gamma * model.Gamma.transpose();
    Eigen::Matrix3d P = d.Q;
    for (int it = 1; it <= maxIterations; ++it) {
        const Eigen::Matrix3d next = riccatiStep(model, C, R, d.Q, P);
        const double change = scaledDifference(next, P);
        P = next;
        if (change < 1e-12) {
            d.iterations = it;
            d.P = P;
            const Eigen::MatrixXd S = C * P * C.transpose() + R;
            d.M = S.ldlt().solve(C * P).transpose();  // P C^T S^-1 (S, P symmetric)
            return d;
        }
    }
    throw std::runtime_error("Kalman filter: the Riccati iteration did not converge in " +
                             std::to_string(maxIterations) + " iterations");
}

double riccatiResidual(const DiscreteModel& model, const KalmanDesign& d) {
    const Eigen::Matrix3d next = riccatiStep(model, d.C, d.R, d.Q, d.P);
    return scaledDifference(next, d.P);
}

SteadyStateKalmanFilter::SteadyStateKalmanFilter(const DiscreteModel& model, const KalmanDesign& design)
    : m_model(model), m_d(design), m_innovation(size_t(design.C.rows()), 0.0) {
    const Eigen::Index p = m_d.C.rows();
    for (Eigen::Index i = 0; i < p; ++i)
        for (int j = 0; j < 3; ++j) m_C.push_back(m_d.C(i, j));
    for (int i = 0; i < 3; ++i)
        for (Eigen::Index j = 0; j < p; ++j) m_M.push_back(m_d.M(i, j));
}

const Eigen::Vector3d& SteadyStateKalmanFilter::correct(const double* y) {
    // x += M (y - C x), each sum in ascending index order as Eigen's
    // matrix-vector product forms it.
    const size_t p = m_innovation.size();
    for (size_t i = 0; i < p; ++i) {
        const double* c = &m_C[3 * i];
        m_innovation[i] = y[i] - ((c[0] * m_x[0] + c[1] * m_x[1]) + c[2] * m_x[2]);
    }
    for (int i = 0; i < 3; ++i) {
        const double* m = &m_M[size_t(i) * p];
        double dx = m[0] * m_innovation[0];
        for (size_t j = 1; j < p; ++j) dx += m[j] * m_innovation[j];
        m_x[i] += dx;
    }
    return m_x;
}

void SteadyStateKalmanFilter::predict(double u) { m_x = m_model.Phi * m_x + m_model.Gamma * u; }

}  // namespace vrths
