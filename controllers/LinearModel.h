#pragma once
// LinearTableModel: the identified linear model of the bare shaking table
// (Eq. 5, the numeric form of Eq. 4), used to design the outer loop, the
// Kalman filter, the disturbance compensator and the disturbance observer.
//
//   d/dt [x, x', x'']^T = A [x, x', x'']^T + B u,     y = C x
//   A = [0 1 0; 0 0 1; a31 a32 a33],  B = [0 0 b3]^T,  C = [1 0 0]      (Eq. 5)
//
// State: platen displacement x [m], velocity x' [m/s], acceleration x''
// [m/s^2]; input u: displacement command into the table's own proportional
// loop [m]. Defaults are the paper's identified values; B_d = [0 0 -1/m_t]^T
// (Eq. 4) needs the platen mass m_t, which defaults to table.platen_mass.
//
// discretizeZoh() gives the zero-order-hold equivalent at T_s,
//   x[k+1] = Phi x[k] + Gamma u[k],   [Phi Gamma; 0 1] = expm([A B; 0 0] T_s),
// computed with Eigen's MatrixFunctions (scaling and squaring Pade).

#include <Eigen/Dense>
#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"
#include "models/Parameters.h"
#include "models/Zoh.h"

namespace vrths {

/// Coefficients of Eq. 5 and the platen mass of Eq. 4.
struct LinearModelParams {
    double a31 = -1.5213e6;                        // A(3,1) [1/s^3]
    double a32 = -5.0257e4;                        // A(3,2) [1/s^2]
    double a33 = -815.2483;                        // A(3,3) [1/s]; a0 = |a33| = 4 beta_e C_tl / V_t
    double b3 = 1.5213e6;                          // B(3) [1/s^3]
    double platenMass = TableParams{}.platenMass;  // m_t in B_d = [0 0 -1/m_t]^T [kg]

    /// Reads model.* from cfg; model.platen_mass = 0 means the table's m_t (table.platenMass).
    static LinearModelParams fromConfig(const Config& cfg, const TableParams& table);
    /// The model.* keys: declarations and reader (LinearModel.cpp).
    static const ParamList<LinearModelParams>& params();
};

/// The model.* parameter declarations shared by every model-based controller.
std::vector<ParamSpec> linearModelParameterSpecs();

/// Zero-order-hold equivalent of the linear model at one sample period.
struct DiscreteModel {
    Eigen::Matrix3d Phi;    ///< state transition over T_s
    Eigen::Vector3d Gamma;  ///< input matrix for an input held over T_s
    double Ts = 0;          ///< sample period [s]
};

class LinearTableModel {
public:
    explicit LinearTableModel(const LinearModelParams& p = LinearModelParams());

    const Eigen::Matrix3d& A() const { return m_A; }
    const Eigen::Vector3d& B() const { return m_B; }
    /// Displacement output row C = [1 0 0] (Eq. 5).
    static Eigen::RowVector3d Cx() { return Eigen::RowVector3d(1, 0, 0); }
    /// Acceleration output row C_a = [0 0 1] (the state holds x'').
    static Eigen::RowVector3d Ca() { return Eigen::RowVector3d(0, 0, 1); }
    const LinearModelParams& params() const { return m_p; }

    /// Continuous transfer function u -> x: b3 / (s^3 - a33 s^2 - a32 s - a31).
    /// Denominator coefficients in ascending powers of s.
    std::vector<double> denominator() const;

    DiscreteModel discretizeZoh(double Ts) const;

private:
    LinearModelParams m_p;
    Eigen::Matrix3d m_A;
    Eigen::Vector3d m_B;
};

/// The configuration a controller reads: ctx.config, or the declared
/// defaults when a caller left it null.
const Config& effectiveConfig(const Config* config);

}  // namespace vrths
