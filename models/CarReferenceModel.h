#pragma once
// CarReferenceModel: the Eigen reference model of the whole car on its 1, 2
// or 4 shaking tables (docs/MODEL.md section 14.5), one state-space ODE
// written independently of the Simbody plant (apps/engines/SimbodyCarPlant)
// and of the matrices of models/Specimen.h: the suspension forces are
// formed one by one from the deflections, linear in the pitch angles.
//
// State layout (N tables):
//   x[0..6)    q   = z_c, theta_c, z_t1, theta_t1, z_t2, theta_t2 [m, rad]
//   x[6..12)   q'  [m/s, rad/s]
//   x[12 + 3j] platen j displacement [m], x[13 + 3j] its velocity [m/s],
//   x[14 + 3j] its load pressure p_L [Pa]          (j = 0..N-1)
// Wheel set i rides rigidly on the platen of its table, z_wi = x_table(i)
// (models/Specimen.h wheelsetsOnTable). Equations (upward, nose-up positive):
//   F1_i = k1 (z_wi - z_t,j(i) - r_i l_t theta_t,j(i)) + c1 (the same in rates)
//   F2_j = k2 (z_tj - z_c - s_j l_c theta_c) + c2 (the same in rates)
//   m_c z_c''       = F2_1 + F2_2,   J_c theta_c'' = l_c (F2_1 - F2_2)
//   m_t z_tj''      = F1 of its two wheel sets - F2_j
//   J_t theta_tj''  = l_t (F1 of its front wheel set - F1 of its rear one)
//   (m_t,p + n_j m_w) x_j'' = A_p p_L,j - sum_{i on table j} F1_i
//   p_L,j' = Eq. 13 with table j's command u_j (models/ReferenceModel.h)
// The square-root argument is clamped at zero (valve saturation), never NaN.
// Fixed-step RK4 (models/Rk4.h), each table's command held over the step.

#include <vector>

#include "Parameters.h"

namespace vrths {

class CarReferenceModel {
public:
    explicit CarReferenceModel(const PlantParams& params);

    int size() const { return 12 + 3 * m_tables; }
    int numTables() const { return m_tables; }

    /// dx/dt at state x with the held commands u[0..N). Returns the number
    /// of tables whose valve square-root argument was clamped at zero.
    int derivative(const double* x, const double* u, double* dx) const;
    /// Advances x by h with `substeps` RK4 steps holding u. Returns the
    /// number of (table, derivative evaluation) pairs with a clamped valve.
    long advance(double* x, const double* u, double h, long substeps);
    /// Whether table j's valve is clamped at state x with command u_j.
    bool valveClamped(const double* x, int table, double u) const;

    const PlantParams& params() const { return m_p; }

private:
    PlantParams m_p;
    int m_tables;
    std::vector<int> m_tableOf;                         // table of each wheel set
    std::vector<double> m_platen;                       // m_t,p + n_j m_w of each table [kg]
    std::vector<double> m_k1, m_k2, m_k3, m_k4, m_tmp;  // RK4 stages
};

}  // namespace vrths
