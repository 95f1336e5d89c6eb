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
#include <array>
#include <string>
#include <vector>

#include "SeismicData.h"
#include "models/Signals.h"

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
    /// Advances one sample from t [s] by one classical RK4 step (models/Rk4.h)
    /// with a_g = ground.at() at the stages' instants and f held: the
    /// benchmark's Simulink ode4 at T_s.
    void stepRk4(const GroundMotion& ground, double t, double force);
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
    double m_Ts;
    Eigen::VectorXd m_z;
    Eigen::VectorXd m_k1, m_k2, m_k3, m_k4, m_tmp;  // stepRk4's stages
};

/// The specimen's force as the benchmark's Simulink diagram computes it from
/// the displacement: f[k] = k_e x[k] + c_e D x[k] + m_e D(D x)[k], D its
/// Derivative block seen at the samples, the backward difference
/// D u[k] = (u[k] - u[k-1]) / T_s, 0 at k = 0 (the block's first output).
/// Against the exact force, D x lags x' by T_s/2 and D(D x) lags x'' by T_s
/// (docs/MODEL.md section 18). One call per sample, in order [m -> N].
class DifferenceForce {
public:
    DifferenceForce(const PhysicalPart& part, double Ts) : m_part(part), m_Ts(Ts) {}
    double operator()(double x);

private:
    PhysicalPart m_part;
    double m_Ts;
    bool m_started = false;
    double m_x1 = 0, m_v1 = 0;  // x[k-1], D x[k-1]
};

/// The force of the physical part moving with floor 1 and with nothing
/// between (an ideal actuator, no delay): f_e = k_e x1 + c_e x1' + m_e x1'',
/// x1'' the substructure's own acceleration under that force (solved, the
/// loop being algebraic) [N].
double idealSpecimenForce(const SeismicFrame& numerical, const PhysicalPart& part, double groundAcceleration);

/// The benchmark's A/D and D/A converters: a quantizer of step q on the
/// signal in metres, saturating at +-limit (q = 2^-18, limit = 3.8 in the
/// benchmark; q = 0: off, the signal passes unchanged).
struct Converter {
    double step = 0;   ///< q [m]; 0: no quantization
    double limit = 0;  ///< saturation [m]; 0: none
    double operator()(double v) const;
};

/// SeismicSubstructure: the frame's numerical substructure as the sampled
/// loop's ReferenceSource (docs/MODEL.md section 18), the reference structure
/// stepped beside it; the seismic analogue of bridge/VbiSubstructure.
///
/// At sample k (t_k = k T_s), from the table's readings y[k] (the loop's
/// sensors: noise, faults):
///   f_e[k]  = y.F_actuator, the measured force of the specimen on the rod [N]
///   x_r[k]  = x_n,1(t_k), the substructure's floor 1 at t_k: the target of
///             this sample (no preview: the benchmark's controller sees the
///             sampled x_n,1(t_k));
///   then both frames advance over [t_k, t_k+1) with a_g(t_k) held and, in
///   the substructure, the force f_e[k - d] held (d = forceDelay: 1 the
///   benchmark's Unit Delay, f_e[-1] = 0; 0 the force of this sample).
/// Recorded signals of row k (before the step): a_g, f_frame (the force the
/// substructure sees over [t_k, t_k+1)), x_n_1..n, x_ref_1..n (the reference
/// structure's floors) [m/s^2, N, m].
/// The criteria's series are kept: x_m[k] = y.x_table (the sensor's
/// reading before any A/D, the benchmark's X_m), x_n and the reference's
/// first three floors.
///
/// With seismic.force = difference (`differenceForce`) f_e[k] is
/// DifferenceForce of y.x_table instead; with seismic.integration = rk4
/// both frames take SeismicFrame::stepRk4 instead of their exact step.
///
/// Timing: references() once per sample, in sample order.
class SeismicSubstructure : public ReferenceSource {
public:
    struct Options {
        int forceDelay = 1;            ///< d: 0 or 1 samples
        bool differenceForce = false;  ///< f_e from the displacement (DifferenceForce of `part`)
        bool rk4 = false;              ///< the frames by RK4 instead of exactly
        PhysicalPart part;             ///< the specimen the difference force is of
    };
    SeismicSubstructure(const FramePartition& partition, GroundMotion ground, double Ts, int forceDelay = 1);
    SeismicSubstructure(const FramePartition& partition, GroundMotion ground, double Ts,
                        const Options& options);
    double reference(long k, double, const Measurement& y) override;
    std::vector<std::string> signalNames() const override { return m_names; }
    std::vector<std::pair<std::string, double>> signals() const override;
    void signalValues(double* out, size_t n) const override;

    /// x_m, x_n (floor 1) and the floors 1..3 of both frames, one value per sample.
    const std::vector<double>& measured() const { return m_xm; }
    const std::array<std::vector<double>, 3>& substructureFloors() const { return m_xn; }
    const std::array<std::vector<double>, 3>& referenceFloors() const { return m_xr; }
    const SeismicFrame& substructure() const { return m_sub; }
    /// f_e[k] of the last reference() call [N].
    double measuredForce() const { return m_lastForce; }
    /// max |.| over the samples so far of x_n_i and x_ref_i, in the order
    /// of signalNames() from x_n_1 on [m].
    const std::vector<double>& floorPeaks() const { return m_peaks; }

private:
    SeismicFrame m_sub, m_ref;
    GroundMotion m_ground;
    double m_Ts;
    Options m_options;
    DifferenceForce m_difference;
    double m_lastForce = 0;  // f_e[k-1] [N]
    std::vector<std::string> m_names;
    std::vector<double> m_values, m_peaks;
    std::vector<double> m_xm;
    std::array<std::vector<double>, 3> m_xn, m_xr;
};

}  // namespace vrths
