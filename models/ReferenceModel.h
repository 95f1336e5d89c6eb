#pragma once
// ReferenceModel: the Eigen reference model of the shaking table with the
// recumbent quarter vehicle, written as one state-space ODE, independently of
// the Simbody plant (docs/MODEL.md section 2; Eq. 13 with the chain of masses).
//
// State layout (n = 3 + 2N, N sprung masses, N = 0 for a bare table):
//   x[0] = x1   platen displacement [m]
//   x[1] = x2   platen velocity [m/s]
//   x[2] = x3   load pressure p_L [Pa]
//   x[3 + 2i]   displacement of sprung mass i (wheel set upward) [m]
//   x[4 + 2i]   velocity of sprung mass i [m/s]
// Equations:
//   (m_t + m_w) x1'' = A_p p_L - F_1
//   m_i x_i''        = F_i - F_{i+1},   F_i = k_i (x_{i-1} - x_i) + c_i (v_{i-1} - v_i)
//   p_L' = -(4 beta_e / V_t)(A_p x2 + C_tl p_L)
//          + (4 beta_e / V_t) (C_d w k_sv) k_p (u - x1) sqrt((p_s - sgn(u - x1) p_L) / rho)
// The square-root argument is clamped at zero (valve saturation), never NaN.
// Integration: classical fixed-step RK4 (models/Rk4.h), the command u held
// over the step.
// The constants of the equations (4 beta_e / V_t, its products with the
// valve gain, the moving mass) are formed once at construction with the
// same operations, in the same order, as the equations above, and the RK4
// stages run on the model's own work arrays: results are bit for bit those
// of the plain expressions.
#include <Eigen/Dense>
#include <vector>

#include "Parameters.h"

namespace vrths {

class ReferenceModel {
public:
    explicit ReferenceModel(const PlantParams& params);

    int size() const { return 3 + 2 * m_n; }
    int numMasses() const { return m_n; }

    /// dx/dt at state x with held command u. Returns true when the valve's
    /// square-root argument was clamped at zero.
    bool derivative(const Eigen::VectorXd& x, double u, Eigen::VectorXd& dx) const {
        return derivative(x.data(), u, dx.data());
    }
    /// The same on arrays of size() values.
    bool derivative(const double* x, double u, double* dx) const;

    /// Advances x by h with `substeps` RK4 steps holding u. Returns the
    /// number of derivative evaluations in which the valve was clamped.
    long advance(Eigen::VectorXd& x, double u, double h, long substeps) {
        return advance(x.data(), u, h, substeps);
    }
    long advance(double* x, double u, double h, long substeps);

    const PlantParams& params() const { return m_p; }

private:
    /// derivative and advance for a chain of kN masses known at compile
    /// time (kN = -1: m_n masses); the public functions dispatch on m_n.
    template <int kN>
    bool derivativeOf(const double* x, double u, double* dx) const;
    template <int kN>
    long advanceOf(double* x, double u, double h, long substeps);

    PlantParams m_p;
    int m_n;
    // Constants of the equations [SI]: A_p, p_s, rho, C_tl, m_t + m_w,
    // -4 beta_e / V_t and (4 beta_e / V_t) (C_d w k_sv) k_p.
    double m_area, m_supply, m_density, m_leakage, m_movingMass, m_minusC, m_flowGain;
    std::vector<double> m_stiffness, m_damping, m_mass;  // the chain, wheel set upward
    std::vector<double> m_k1, m_k2, m_k3, m_k4, m_tmp;   // RK4 stages
};

}  // namespace vrths
