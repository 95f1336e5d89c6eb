#pragma once
// Steady-state Kalman filter on the ZOH model of Eq. 5 (docs/MODEL.md section 4).
//
// Model:  x[k+1] = Phi x[k] + Gamma (u[k] + w[k]),   y[k] = C_m x[k] + v[k]
//   w: white process noise on the input channel, variance q [m^2]
//      (Q = q Gamma Gamma^T: the model's errors enter where the specimen's
//      equivalent disturbance enters, Eq. 2);
//   v: white measurement noise, R = diag(sigma_x^2[, sigma_a^2]);
//   C_m = [1 0 0] (displacement) or [1 0 0; 0 0 1] (displacement and
//   acceleration: the state holds x'').
//
// Steady state: P = P[k|k-1] solves the discrete algebraic Riccati equation
//   P = Phi (P - P C^T (C P C^T + R)^-1 C P) Phi^T + Q,
// found by iterating the Riccati recursion from P = Q until the scaled
// change max|dP_ij|/sqrt(P_ii P_jj) is below 1e-12; the corrector gain is
// M = P C^T (C P C^T + R)^-1.
//
// Timing at sample k (predictor/corrector):
//   correct(y[k]):  x_hat[k|k]   = x_hat[k|k-1] + M (y[k] - C x_hat[k|k-1])
//   (the control law uses x_hat[k|k])
//   predict(u[k]):  x_hat[k+1|k] = Phi x_hat[k|k] + Gamma u[k]
// with x_hat[0|-1] = 0 (the plant starts at rest). u[k] is the command
// applied to the *model*: u_r for drc, u_c for dob (the compensated table
// behaves like the bare table driven by that command, docs/MODEL.md section 5).

#include <Eigen/Dense>
#include <vector>

#include "LinearModel.h"

namespace vrths {

struct KalmanDesign {
    Eigen::MatrixXd C;   ///< measurement rows (p x 3)
    Eigen::MatrixXd R;   ///< measurement noise covariance (p x p)
    Eigen::Matrix3d Q;   ///< process noise covariance
    Eigen::Matrix3d P;   ///< steady-state prediction covariance P[k|k-1]
    Eigen::MatrixXd M;   ///< corrector gain (3 x p)
    int iterations = 0;  ///< Riccati iterations to convergence
};

/// Solves the DARE by iteration; throws std::runtime_error when it does
/// not converge within maxIterations.
KalmanDesign designSteadyStateKalman(const DiscreteModel& model, const Eigen::MatrixXd& C,
                                     const Eigen::MatrixXd& R, double inputNoiseVariance,
                                     int maxIterations = 200000);

/// Residual of the DARE at d.P: max |F(P) - P|_ij / sqrt(P_ii P_jj).
double riccatiResidual(const DiscreteModel& model, const KalmanDesign& d);

class SteadyStateKalmanFilter {
public:
    SteadyStateKalmanFilter(const DiscreteModel& model, const KalmanDesign& design);

    /// Corrects the prediction with y[k] (size = rows of C); returns x_hat[k|k].
    const Eigen::Vector3d& correct(const Eigen::VectorXd& y) { return correct(y.data()); }
    /// The same with y[k] as an array of rows-of-C values.
    const Eigen::Vector3d& correct(const double* y);
    /// Propagates x_hat[k|k] with the model input u[k] to x_hat[k+1|k].
    void predict(double u);

    /// x_hat[k|k] after correct(), x_hat[k+1|k] after predict().
    const Eigen::Vector3d& estimate() const { return m_x; }
    void reset() { m_x.setZero(); }
    const KalmanDesign& design() const { return m_d; }

private:
    DiscreteModel m_model;
    KalmanDesign m_d;
    Eigen::Vector3d m_x = Eigen::Vector3d::Zero();
    // C and M row-major in arrays, and the innovation: the per-sample
    // correction runs without temporaries (allocations).
    std::vector<double> m_C, m_M, m_innovation;
};

}  // namespace vrths
