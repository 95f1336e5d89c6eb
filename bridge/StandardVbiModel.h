#pragma once
// StandardVbiModel: the Eigen standard model of RTHS for any specimen
// (models/Specimen.h: the quarter vehicle, the car on 1, 2 or 4 tables): its
// tables ideal (transfer function 1), so every platen follows the mean of
// the track under its wheel sets exactly, z_w = G y (the specimen's axles
// p .. p + w - 1, VbiParams::physicalAxles); the specimen, the train's other
// axles and the bridge as one monolithic ODE, written independently of the
// Simbody standard coupling (forces/BridgeCoupling.h) that implements the
// same equations (docs/MODEL.md section 7: the track under each axle, the
// full train; section 14.8: the loads and the bridge's q'').
//
// The specimen through the matrices of its description (specimenMatrices:
// M, K, C, K_w, C_w with M diagonal) and each wheel set's own k_w, c_w (the
// sums over the elements whose lower point it is): the elements push the
// wheel sets down by F_w = k_w z_w - K_w^T q + c_w z_w' - C_w^T q', and each
// axle's load is R = G (W + F_w + m_w z_w'') (load = moving-force: load.force
// on each, no mass coupling). The bridge's q'': the numerical vehicles'
// wheels stay within one span each, so the modal mass M_b with their terms,
// A0, is block diagonal (a dense LDL^T per loaded span, M_b elsewhere);
// the specimen's wheel sets, which may stand on two spans at once (G couples
// them), on top of A0 by the Woodbury identity (a w x w solve, w <= 4).
//
// State layout (n bridge modes, N specimen coordinates, J numerical
// vehicles of M masses):
//   s[0..n) q (downward) [m], s[n..2n) q' [m/s]
//   s[2n + 2c], s[2n + 2c + 1]   specimen coordinate c (models/Specimen.h) and its rate
//   s[2n + 2N + 2(j M + i) (+1)] numerical vehicle j's mass i, the same way
// Fixed-step RK4 (the engine's substeps), each substep split where an axle
// passes over a support (bridge/SupportPassage.h): there the track's slope
// kinks, the wheel sets' velocity and the dampers' forces jump, and an RK4
// step across the jump would be first order. Over each piece every axle
// stays on the span it is on at the piece's middle (its mode shapes
// continued to the piece's ends), so the jump falls between two steps.
//
// Not for two threads at once: derivative keeps the last track profile and
// its scratch (one model per thread, as every engine builds its own).

#include <Eigen/Dense>
#include <vector>

#include "ModalBridge.h"
#include "TrackIrregularity.h"
#include "VbiParams.h"
#include "models/Parameters.h"
#include "models/Specimen.h"

namespace vrths {

class StandardVbiModel {
public:
    StandardVbiModel(const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                     const PlantParams& plant);

    int size() const { return 2 * m_n + 2 * m_specimen.coordinates + 2 * m_train.coordinates * m_J; }
    int numTables() const { return m_tables; }
    /// The specimen's coordinates q_v (models/Specimen.h).
    int numCoordinates() const { return m_specimen.coordinates; }
    /// Specimen coordinate c of state s [m or rad].
    double coordinate(const Eigen::VectorXd& s, int c) const { return s[2 * m_n + 2 * c]; }

    struct Outputs {
        std::vector<double> tableX, tableV,
            tableA;                        ///< each platen: the mean of its axles' track [m, m/s, m/s^2]
        std::vector<double> axleLoad;      ///< R_i of each specimen axle, downward [N]
        std::vector<double> axleTrack;     ///< y_i [m]
        std::vector<double> irregularity;  ///< z(x_i) [m]
        std::vector<double> acceleration;  ///< q_v'' [m/s^2, rad/s^2]
        double trainCarbodyAccMax = 0;     ///< max_j |a| of the numerical vehicles' top masses [m/s^2]
    };
    /// ds/dt at time t; fills the outputs of that instant when out != nullptr.
    void derivative(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds, Outputs* out = nullptr) const;
    /// s from t to t + h by `substeps` RK4 steps, split at the supports.
    void advance(double t, Eigen::VectorXd& s, double h, long substeps);
    /// Midspan deflection of span k (downward) [m].
    double midspan(const Eigen::VectorXd& s, int span) const;

private:
    /// A specimen's linear dynamics with its wheel sets as inputs (header).
    struct Dynamics {
        int coordinates = 0, wheelsets = 0;
        Eigen::VectorXd Minv;          // 1 / diag(M)
        Eigen::MatrixXd K, C, Kw, Cw;  // models/Specimen.h
        Eigen::VectorXd kw, cw;        // each wheel set's own k, c
        Eigen::VectorXd weight, mass;  // W_i / g [kg], m_w [kg]
        explicit Dynamics(const SpecimenDescription& d = {});
        /// From q, q' (x[2c], x[2c + 1]) and the wheel sets' z_w, z_w': q'
        /// and q'' into dx[2c], dx[2c + 1], and F_w (header) into Fw.
        void evaluate(const double* x, const double* zw, const double* zwd, double* dx, double* Fw) const;
    };
    /// ds/dt at time t, each axle on the span it is on at spanTime.
    void derivative(double t, double spanTime, const Eigen::VectorXd& s, Eigen::VectorXd& ds,
                    Outputs* out) const;

    ModalBridge m_bridge;
    VbiParams m_vbi;
    int m_n, m_tables, m_axles, m_J;
    SpecimenDescription m_description;
    Dynamics m_specimen, m_train;      // the specimen; the numerical vehicles (train = vehicles)
    Eigen::MatrixXd m_G, m_massTrack;  // G; G diag(m_w) G (w x w)
    bool m_specimenMassive;            // its wheel sets' masses load the bridge (load = quarter-vehicle)
    Eigen::VectorXd m_movingForce;     // load = moving-force: each specimen axle's [N]
    std::vector<int> m_trainVehicle;   // per axle: its numerical vehicle, or -1
    // The track under every axle from one cos/sin per cosine.
    AxleIrregularity m_axleIrregularity;
    mutable Eigen::VectorXd m_z, m_dz, m_ddz;  // its z, z', z'' at m_profileFront [m]
    mutable double m_profileFront;
    Eigen::VectorXd m_modalMass, m_modalDamping, m_modalStiffness;  // M_b, C_b, K_b (diagonal)
    // derivative's scratch: every axle's phi, span, y, y', b and load S;
    // the specimen's z_w, z_w', F_w, q''; each span's block of the modal
    // mass with the numerical vehicles' wheels (loaded spans only) and its
    // LDL^T; the specimen's Woodbury columns.
    mutable Eigen::MatrixXd m_Phi, m_X;
    mutable std::vector<int> m_span;
    mutable Eigen::VectorXd m_y, m_yd, m_b, m_S, m_qdd, m_zw, m_zwd, m_Fw, m_ap, m_Sp;
    mutable std::vector<Eigen::MatrixXd> m_block;
    mutable std::vector<Eigen::LDLT<Eigen::MatrixXd>> m_ldlt;
    mutable std::vector<char> m_loaded;
    /// x <- A0^-1 x, A0 the block-diagonal modal mass with the numerical
    /// vehicles' wheels (m_block, m_ldlt).
    void solveBlocks(Eigen::Ref<Eigen::VectorXd> x) const;
    Eigen::VectorXd m_k1, m_k2, m_k3, m_k4, m_tmp;
    std::vector<double> m_kinks;  // the times an axle is over a support [s], ascending
};

}  // namespace vrths
