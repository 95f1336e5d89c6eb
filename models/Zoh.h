#pragma once
// Exact discretization of a linear system whose inputs are held over each
// sample (zero-order hold), used by the table's identified model
// (controllers/LinearModel) and the seismic frame (bridge/SeismicFrame):
//   x[k+1] = Phi x[k] + Gamma u[k],   [Phi Gamma; 0 I] = expm([A B; 0 0] T_s),
// computed with Eigen's MatrixFunctions (scaling and squaring Pade).

#include <Eigen/Dense>
#include <utility>

namespace vrths {

/// Zero-order-hold discretization of any (A, B) pair via expm of the
/// augmented matrix M = [A B; 0 0] T_s. Returns (Phi, Gamma). M is first
/// balanced exactly (expm(M) = D expm(D^-1 M D) D^-1, D from
/// balancingScales): for Eq. 5 at 1 ms its entries span 1e-3 to 1.5e3, and
/// unbalanced scaling and squaring loses ~6 digits in the small entries.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> zohDiscretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                          double Ts);

/// Diagonal balancing (Parlett-Reinsch, powers of 2, so exact): d such that
/// diag(d)^-1 M diag(d) has rows and columns of similar size.
Eigen::VectorXd balancingScales(const Eigen::MatrixXd& M);

}  // namespace vrths
