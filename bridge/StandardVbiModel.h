#pragma once
// StandardVbiModel: the Eigen reference of the standard RTHS model (the
// shaking table's transfer function is 1: the wheel set follows the track
// under it exactly), the vehicle-bridge system as one monolithic ODE,
// written independently of the Simbody BridgeCoupling force element that
// implements the same equations (see forces/BridgeCoupling.h for them).
//
// State layout (n bridge modes, N sprung masses):
//   s[0..n)          q_j   modal displacements, downward [m]
//   s[n..2n)         q_j'  [m/s]
//   s[2n + 2i]       x_i   sprung mass i, upward, from static equilibrium [m]
//   s[2n + 2i + 1]   x_i'  [m/s]
//   s[2n + 2N + 2(j M + i) (+1)]  numerical vehicle j's mass i (train =
//                    vehicles, VbiParams.h, M masses each), the same way
// With the full train of numerical vehicles every wheel (the physical one
// and the numerical ones) follows the track under it rigidly; each span's
// modes solve (M_s + sum_wheels m_w phi phi^T) q_s'' = rhs_s by a dense
// LDL^T per span.
// Fixed-step RK4 (reference.substeps per control sample).

#include <Eigen/Dense>

#include "ModalBridge.h"
#include "TrackIrregularity.h"
#include "VbiParams.h"
#include "models/Parameters.h"

namespace vrths {

class StandardVbiModel {
public:
    StandardVbiModel(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                     const PlantParams& plant);

    int size() const { return 2 * m_n + 2 * m_N + 2 * m_trainMasses * m_vbi.numTrainVehicles(); }
    int numModes() const { return m_n; }

    struct Outputs {
        double wheelX = 0, wheelV = 0, wheelA = 0;  // wheel set, upward [m, m/s, m/s^2]
        double contactForce = 0;                    // R, downward on the bridge [N]
        double irregularity = 0;                    // z(x_v) [m]
        double trainCarbodyAccMax = 0;              // max_j |a| of the numerical vehicles' top masses [m/s^2]
    };
    /// ds/dt at time t; fills the outputs of that instant when out != nullptr.
    void derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds, Outputs* out = nullptr) const;
    void advance(double t, Eigen::VectorXd& s, double h, long substeps);
    /// Midspan deflection of span k (downward) [m].
    double midspan(const Eigen::VectorXd& s, int span) const;

    const ModalBridge& bridge() const { return m_bridge; }

private:
    ModalBridge m_bridge;
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    PlantParams m_plant;
    int m_n, m_N;
    int m_trainMasses;  // sprung masses per numerical vehicle
    Eigen::VectorXd m_k1, m_k2, m_k3, m_k4, m_tmp;
    mutable Eigen::VectorXd m_phi;         // scratch: the physical wheel's phi
    mutable Eigen::MatrixXd m_trainPhi;    // numerical wheels' phi, one column each
    AxleIrregularity m_trainIrregularity;  // z, z', z'' under the numerical wheels
    mutable Eigen::VectorXd m_trainZ, m_trainDz, m_trainDdz;
};

}  // namespace vrths
