#pragma once
// ReferenceModel: the Eigen reference model of the shaking tables with any
// specimen of models/Specimen.h standing on them (the quarter vehicle's
// chain, the car on 1, 2 or 4 tables, or nothing: the bare table), written
// as one state-space ODE independently of the Simbody plant (docs/MODEL.md
// section 2, Eq. 13 per table; section 14.5 for the car).
//
// State layout (n = the description's coordinates, T tables, S = 3 states
// per table with Eq. 13's actuator, 5 with the benchmark's; size 2n + ST):
//   x[0..n)       q    the specimen's coordinates (each body's bounce, then
//                      its pitch if it pitches) [m, rad]
//   x[n..2n)      q'   [m/s, rad/s]
//   x[2n + Sj]    x_j  platen j's displacement [m]      (j = 0..T-1)
//   x[2n + Sj+1]  v_j  its velocity [m/s]
//   x[2n + Sj+2]  p_L,j its load pressure [Pa] (Eq. 13), or
//                 f_j  the benchmark actuator's force [N], then
//   x[2n + Sj+3]  y_j  the benchmark's servo valve output [N/s]
//   x[2n + Sj+4]  y_j' [N/s^2]
// The wheel sets ride rigidly on their table's platen (z_w = x_table(w));
// an anchor (the spring specimen's k_e, c_e) pushes its platen by -k x - c v.
// Equations: the specimen's by SpecimenDynamics, each platen's and p_L,j's
// those of docs/MODEL.md sections 2 (Eq. 13) and 14.1, with table j's own
// TableParams; the benchmark actuator's (f_j, y_j) those of section 17.
// The square-root argument is clamped at zero (valve saturation), never
// NaN; a benchmark force at its limit counts as clamped. Integration:
// classical fixed-step RK4 (models/Rk4.h), each table's command held over
// the step. The constants of Eq. 13 (4 beta_e / V_t, its product with the
// valve gain, the moving masses) are formed once at construction; the RK4
// stages run on the model's own work arrays: a step allocates nothing.
#include <Eigen/Dense>
#include <vector>

#include "Parameters.h"
#include "Specimen.h"
#include "SpecimenDynamics.h"

namespace vrths {

class ReferenceModel {
public:
    explicit ReferenceModel(const PlantParams& params);

    int size() const { return 2 * m_n + m_stride * m_tables; }
    /// The specimen's coordinates q (0 for the bare table).
    int numCoordinates() const { return m_n; }
    int numTables() const { return m_tables; }
    /// Index in the state of table j's platen displacement (its velocity and
    /// its actuator's states follow).
    int tableIndex(int j) const { return 2 * m_n + m_stride * j; }
    /// Table j's actuator force on its platen [N] and load pressure [Pa]
    /// (0 with the benchmark's actuator, which has none) at state x.
    double actuatorForce(const double* x, int table) const;
    double loadPressure(const double* x, int table) const;

    /// dx/dt at state x with the held commands u[0..T) (arrays of size()
    /// values). Returns the number of tables whose valve square-root
    /// argument was clamped at zero.
    int derivative(const double* x, const double* u, double* dx) const;
    int derivative(const Eigen::VectorXd& x, const double* u, Eigen::VectorXd& dx) const {
        return derivative(x.data(), u, dx.data());
    }
    /// Advances x by h with `substeps` RK4 steps holding u. Returns the
    /// number of (table, derivative evaluation) pairs with a clamped valve.
    long advance(double* x, const double* u, double h, long substeps);
    long advance(Eigen::VectorXd& x, const double* u, double h, long substeps) {
        return advance(x.data(), u, h, substeps);
    }
    /// Whether table j's valve is clamped (the benchmark's force at its
    /// limit) at state x with command u_j.
    bool valveClamped(const double* x, int table, double u) const;

private:
    /// derivative and advance with kN coordinates on kT tables known at
    /// compile time (-1: the model's), with Eq. 13's actuator on every table
    /// or the benchmark's; the public functions dispatch.
    template <int kN, int kT, bool kBenchmark>
    int derivativeOf(const double* x, const double* u, double* dx) const;
    template <int kN, int kT, bool kBenchmark>
    long advanceOf(double* x, const double* u, double h, long substeps);
    /// The force the benchmark's actuator applies for its state f (clipped).
    double benchmarkForce(double f) const;

    /// Eq. 13's constants of one table [SI]: A_p, p_s, rho, C_tl, the
    /// moving mass m_t + its wheel sets' m_w, -4 beta_e / V_t and
    /// (4 beta_e / V_t) (C_d w k_sv) k_p.
    struct Table {
        double area, supply, density, leakage, movingMass, minusC, flowGain;
    };

    /// An anchor's platen slot in the state, k [N/m], c [N*s/m].
    struct Anchor {
        int at;
        double k, c;
    };

    PlantParams m_p;
    SpecimenDescription m_d;
    int m_stride;  // states per table
    SpecimenDynamics m_specimen;
    int m_n, m_tables;
    std::vector<Table> m_table;
    std::vector<Anchor> m_anchors;
    std::vector<double> m_k1, m_k2, m_k3, m_k4, m_tmp;  // RK4 stages
};

}  // namespace vrths
