#pragma once
// CarStandardModel: the Eigen standard model of the whole car on the bridge
// (docs/MODEL.md section 14.8): its tables ideal (transfer function 1), so
// every platen follows the mean of the track under its axles exactly; the
// car and the bridge as one monolithic ODE, written independently of the
// Simbody CarBridgeCoupling (forces/) that implements the same equations:
// the car through the matrices of models/Specimen.h, the bridge's modes
// through the modal mass matrix, diagonal but for the wheel sets' rank-4
// term (solved by the Woodbury identity).
//
// Axle i at x_i(t) = x_front(t) - d_i (CarSubstructure.h), on the track
//   y_i = -phi_i^T q + z(x_i),  y_i' = -(phi_i^T q' + v phi_i'^T q) + v z'(x_i),
//   y_i'' = -phi_i^T q'' - b_i + v^2 z''(x_i),  b_i = 2 v phi_i'^T q' + v^2 phi_i''^T q,
// the wheel sets on their platens z_w = G y (G averages over each table's
// axles: I for 4 tables), and with F1 = k1 (z_w - E q_v) + c1 (z_w' - E q_v'):
//   M q_v'' + C q_v' + K q_v = K_w z_w + C_w z_w'
//   R = W + G (F1 + m_w z_w'')                  (each axle's load, downward)
//   (M_b + m_w Phi G Phi^T) q'' = -C_b q' - K_b q + Phi (W + G F1 + m_w G (v^2 z'' - b))
// (G G = G). load = moving-force: R = W and no mass coupling.
//
// State layout (n bridge modes):
//   s[0..n) q, s[n..2n) q', s[2n..2n+6) q_v (models/Specimen.h), s[2n+6..2n+12) q_v'.
// Fixed-step RK4 (the engine's substeps), each substep split where an axle
// passes over a support: there the track's slope (the mode shapes' slope
// under the axle) kinks, the wheel sets' velocity and the primary dampers'
// forces jump, and an RK4 step across the jump would be first order. Over
// each piece every axle stays on the span it is on at the piece's middle
// (its mode shapes continued to the piece's ends), so the jump falls
// between two steps.
//
// Not for two threads at once: derivative keeps the last track profile
// (one model per thread, as every engine builds its own).

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "ModalBridge.h"
#include "TrackIrregularity.h"
#include "VbiParams.h"
#include "models/Parameters.h"

namespace vrths {

class CarStandardModel {
public:
    CarStandardModel(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                     const PlantParams& plant);

    int size() const { return 2 * m_n + 12; }
    int numModes() const { return m_n; }
    int numTables() const { return m_tables; }

    struct Outputs {
        std::vector<double> tableX, tableV,
            tableA;                           ///< each platen: the mean of its axles' track [m, m/s, m/s^2]
        std::vector<double> axleLoad;         ///< R_i [N]
        std::vector<double> axleTrack;        ///< y_i [m]
        std::vector<double> irregularity;     ///< z(x_i) [m]
        std::vector<double> carAcceleration;  ///< q_v'' [m/s^2, rad/s^2]
    };
    /// ds/dt at time t; fills the outputs of that instant when out != nullptr.
    void derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds, Outputs* out = nullptr) const;
    /// s from t to t + h by `substeps` RK4 steps, split at the supports.
    void advance(double t, Eigen::VectorXd& s, double h, long substeps);
    double midspan(const Eigen::VectorXd& s, int span) const;

private:
    /// ds/dt at time t, each axle on the span it is on at spanTime.
    void derivative(double t, double spanTime, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                    Outputs* out) const;

    ModalBridge m_bridge;
    VbiParams m_vbi;
    // The track under the four axles from one cos/sin per cosine (the
    // irregularity's cost is most of the model's with a profile on).
    AxleIrregularity m_axleIrregularity;
    mutable Eigen::VectorXd m_z, m_dz, m_ddz;  // its z, z', z'' at m_profileFront [m]
    mutable double m_profileFront = NAN;
    PlantParams m_plant;
    int m_n, m_tables;
    Eigen::MatrixXd m_M, m_K, m_C, m_Kw, m_Cw, m_E;                 // the car (models/Specimen.h)
    Eigen::Matrix4d m_G;                                            // averaging over each table's axles
    Eigen::VectorXd m_modalMass, m_modalDamping, m_modalStiffness;  // M_b, C_b, K_b (diagonal)
    Eigen::VectorXd m_k1, m_k2, m_k3, m_k4, m_tmp;
    std::vector<double> m_kinks;  // the times an axle is over a support [s], ascending
};

}  // namespace vrths
