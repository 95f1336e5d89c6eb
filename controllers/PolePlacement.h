#pragma once
// Discrete outer-loop design (Eqs. 9-11, docs/MODEL.md section 4).
//
// Desired poles p_i are given in the s-plane [rad/s] and mapped to the
// z-plane by z_i = exp(p_i T_s). With the ZOH model (Phi, Gamma) of Eq. 5:
//   q(z) = prod_i (z - z_i)                      characteristic polynomial
//   K_f  = [0 0 1] [Gamma  Phi Gamma  Phi^2 Gamma]^-1 q(Phi)     (Eq. 9, Ackermann)
//   K_0  = 1 / ( C (I - Phi + Gamma K_f)^-1 Gamma )              (Eq. 10, unit DC gain)
//   u_r  = K_0 x_r - K_f x_hat                                    (Eq. 11)
// Eq. 9 of the paper writes the controllability matrix in the reverse column
// order and picks its first row; that is the same gain.

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "LinearModel.h"

namespace vrths {

using Complex = std::complex<double>;

/// Parses a comma-separated list of complex numbers in rad/s, each written
/// as a real number, an imaginary number ("5j"), or "a+bj" / "a-bj" ("i" is
/// accepted for "j"). Checks: every entry parses and is finite, exactly
/// `count` entries, complex entries come in conjugate pairs, every Re < 0.
/// Throws ConfigError(key, text, reason) otherwise.
std::vector<Complex> parsePoleList(const std::string& key, const std::string& text, int count);

/// Monic polynomial with the given roots; coefficients in ascending powers
/// (c[0] + c[1] z + ... + z^n). Roots must be closed under conjugation.
Eigen::VectorXd polynomialFromRoots(const std::vector<Complex>& roots);

/// Result of the outer-loop design at one sample period.
struct OuterLoopDesign {
    std::vector<Complex> sPoles;  ///< requested poles [rad/s]
    std::vector<Complex> zPoles;  ///< z = exp(p T_s)
    Eigen::RowVector3d Kf;        ///< state feedback gain (Eq. 9) [1, s, s^2]
    double K0 = 1;                ///< feedforward gain (Eq. 10) [-]
};

/// Ackermann gain of Eq. 9 placing eig(Phi - Gamma K_f) at zPoles.
Eigen::RowVector3d ackermannGain(const Eigen::Matrix3d& Phi, const Eigen::Vector3d& Gamma,
                                 const std::vector<Complex>& zPoles);

/// K_0 of Eq. 10: unit DC gain from x_r to C x of the closed loop.
double unitDcGainFeedforward(const Eigen::Matrix3d& Phi, const Eigen::Vector3d& Gamma,
                             const Eigen::RowVector3d& C, const Eigen::RowVector3d& Kf);

/// Eigenvalues of M after the exact diagonal balancing of
/// balancingScales(): closed-loop matrices of the [x, x', x''] model have
/// entries from 1e-7 to 1e4, and unbalanced eigenvalues lose ~7 digits.
std::vector<Complex> eigenvaluesBalanced(const Eigen::MatrixXd& M);

/// The whole design of Eqs. 9-10 for s-plane poles.
OuterLoopDesign designOuterLoop(const DiscreteModel& model, const std::vector<Complex>& sPoles);

}  // namespace vrths
