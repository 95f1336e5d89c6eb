#include "Zoh.h"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace vrths {

Eigen::VectorXd balancingScales(const Eigen::MatrixXd& M) {
    Eigen::MatrixXd B = M;
    Eigen::VectorXd d = Eigen::VectorXd::Ones(M.rows());
    for (int sweep = 0; sweep < 100; ++sweep) {
        bool changed = false;
        for (Eigen::Index i = 0; i < B.rows(); ++i) {
            const double c = B.col(i).cwiseAbs().sum() - std::abs(B(i, i));
            const double r = B.row(i).cwiseAbs().sum() - std::abs(B(i, i));
            if (c == 0 || r == 0) continue;
            const double f = std::exp2(std::round(0.5 * std::log2(r / c)));  // exact power of 2
            if (f == 1.0) continue;
            B.col(i) *= f;  // B <- F^-1 B F with F = diag(.., f, ..)
            B.row(i) /= f;
            d[i] *= f;
            changed = true;
        }
        if (!changed) break;
    }
    return d;
}

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> zohDiscretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                          double Ts) {
    const Eigen::Index n = A.rows(), m = B.cols();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
    M.topLeftCorner(n, n) = A * Ts;
    M.topRightCorner(n, m) = B * Ts;
    const Eigen::VectorXd d = balancingScales(M);
    const Eigen::MatrixXd Mb = d.cwiseInverse().asDiagonal() * M * d.asDiagonal();
    const Eigen::MatrixXd E = d.asDiagonal() * Mb.exp() * d.cwiseInverse().asDiagonal();
    return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

}  // namespace vrths
