#pragma once
// SeismicFrame: a linear frame of n floors under ground acceleration and a
// force on floor 1 (docs/MODEL.md section 18),
//
//   Mm x'' + C x' + K x = -Mg iota a_g - e1 f,    iota = [1 .. 1]^T, e1 = [1 0 .. 0]^T,
//
// x the floors' displacements relative to the ground [m]. The reference
// structure is (M, C, K) with Mg = M and f = 0; the benchmark's numerical
// substructure is (MN, CN, KN) with Mg = M (the whole frame's inertia is
// excited) and f = f_e, the specimen's measured force [N].
//
// Timing contract: the state is at t_k = k T_s; step(a_g, f) advances it to
// t_k+1 with a_g and f held over [t_k, t_k+1) (zero-order hold), exactly:
// z = [x; x'], z[k+1] = Phi z[k] + Gamma [a_g; f], [Phi Gamma; 0 I] =
// expm([A B; 0 0] T_s) (models/Zoh.h), so the only error is the hold itself.

#include <Eigen/Dense>

#include "SeismicData.h"

namespace vrths {

class SeismicFrame {
public:
    /// Mm, C, K: the frame's own matrices; Mg: the mass the ground
    /// acceleration excites; Ts: the sample period [s].
    SeismicFrame(const Eigen::MatrixXd& Mm, const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                 const Eigen::MatrixXd& Mg, double Ts);
    /// The whole frame (nothing physical): M x'' + C x' + K x = -M iota a_g.
    static SeismicFrame reference(const FramePartition& p, double Ts);
    /// The numerical substructure: MN x'' + CN x' + KN x = -M iota a_g - e1 f_e.
    static SeismicFrame numerical(const FramePartition& p, double Ts);

    /// Advances one sample with a_g [m/s^2] and f [N] held.
    void step(double groundAcceleration, double force);
    /// Sets the state (x [m], x' [m/s]) at the current instant.
    void setState(const Eigen::VectorXd& x, const Eigen::VectorXd& v);

    Eigen::Index floors() const { return m_n; }
    Eigen::VectorXd displacement() const { return m_z.head(m_n); }
    Eigen::VectorXd velocity() const { return m_z.tail(m_n); }
    /// x'' at the current instant with a_g and f applied [m/s^2].
    Eigen::VectorXd acceleration(double groundAcceleration, double force) const;
    /// d x'' / d f: the floors' acceleration per newton on floor 1 [m/s^2/N].
    Eigen::VectorXd accelerationPerForce() const { return m_B.col(1).tail(m_n); }
    const Eigen::MatrixXd& Phi() const { return m_Phi; }
    const Eigen::MatrixXd& Gamma() const { return m_Gamma; }

private:
    Eigen::Index m_n;
    Eigen::MatrixXd m_A, m_B;  // continuous: z' = A z + B [a_g; f]
    Eigen::MatrixXd m_Phi, m_Gamma;
    Eigen::VectorXd m_z;
};

/// The force of the physical part moving with floor 1 and with nothing
/// between (an ideal actuator, no delay): f_e = k_e x1 + c_e x1' + m_e x1'',
/// x1'' the substructure's own acceleration under that force (solved, the
/// loop being algebraic) [N].
double idealSpecimenForce(const SeismicFrame& numerical, const PhysicalPart& part, double groundAcceleration);

}  // namespace vrths
