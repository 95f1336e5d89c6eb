#pragma once
// The sprung chain of a quarter vehicle on a prescribed wheel motion: the
// numerical quarter vehicles of the full train (train = vehicles,
// VbiParams.h) in the RTHS substructure and in the Simbody standard model.
// Plain C++/Eigen.
//
// Chain (docs/MODEL.md section 2, upward positive, from static equilibrium):
// suspension i (k_i, c_i) below mass i, the lower body the wheel for i = 0,
//   F_i = k_i (x_{i-1} - x_i) + c_i (x_{i-1}' - x_i'),   x_{-1} = x_w
//   m_i x_i'' = F_i - F_{i+1}
// State s = [x_0, x_0', x_1, x_1', ...] [m, m/s].
// The wheel-rail force of the vehicle, downward on the track (Eq. 12 with
// sum_i m_i x_i'' = F_0):
//   R = (m_w + sum_i m_i) g + F_0 + m_w x_w''

#include <Eigen/Core>

#include "models/Parameters.h"

namespace vrths {

/// ds/dt of the chain on the wheel (x_w [m], x_w' [m/s]); returns the
/// primary suspension force F_0 [N] (upward on the first mass). s and ds
/// have 2 * masses.size() elements; allocation-free.
double sprungChainDerivative(const VehicleParams& vehicle, double wheelX, double wheelV,
                             const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> ds);

/// One RK4 step of length h [s] of the chain with the wheel moving linearly,
/// x_w(t0 + tau) = wheelX + wheelV tau; scratch k1..k4, tmp of s's size.
void advanceSprungChain(const VehicleParams& vehicle, double wheelX, double wheelV, double h,
                        Eigen::Ref<Eigen::VectorXd> s, Eigen::VectorXd& k1, Eigen::VectorXd& k2,
                        Eigen::VectorXd& k3, Eigen::VectorXd& k4, Eigen::VectorXd& tmp);

/// Total mass m_w + sum_i m_i [kg].
double vehicleTotalMass(const VehicleParams& vehicle);

/// The vehicle with every mass, stiffness and damping times factor (> 0):
/// the same natural frequencies, mode shapes and damping ratios, the static
/// load times factor.
VehicleParams scaledVehicle(const VehicleParams& vehicle, double factor);

}  // namespace vrths
