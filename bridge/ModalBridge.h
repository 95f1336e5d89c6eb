#pragma once
// ModalBridge: the numerical substructure of the RTHS, a bridge of K simply
// supported Euler-Bernoulli spans by modal superposition (docs/MODEL.md section 7),
// loaded by one moving point force (the interaction force F_I of Eq. 12).
// Plain C++/Eigen: nothing here includes Simbody (an adapter elsewhere
// connects it to the multibody system).
//
// Model, span k of length L, mode number n = 1..N (spans are simply
// supported and uncoupled, so every span's modes are independent):
//
//   phi_n(x)  = sin(n pi x / L),         x local, 0 <= x <= L
//   omega_n   = (n pi / L)^2 sqrt(EI / m̄)                         [rad/s]
//   M_n       = m̄ L / 2                  (modal mass, same for every n) [kg]
//   M_n q̈_n + 2 zeta omega_n M_n q̇_n + omega_n^2 M_n q_n = P_n(t)
//   P_n(t)    = phi_n(x_v(t)) F(t)        if the force sits on span k, else 0
//   w(x, t)   = sum_n phi_n(x) q_n(t)     deflection of span k at local x
//
// Sign convention: F is positive downward (F_I of Eq. 12 is the weight plus
// the inertia forces, downward positive) and so are q_n and the deflection
// w: a positive F gives a positive (downward) w. The track deformation under
// the wheel, y = w(x_v), is therefore a downward displacement; the vertical
// track coordinate (upward positive) is -y. Code that drives the table with
// an upward-positive displacement flips the sign once, at that boundary.
//
// Geometry: global x is measured along the track from the left support of
// the first span; span k starts at sum_{i<k} (L_i + gap). On a gap or off
// the bridge there is no span: the force loads no mode (the 0.1 m gap is
// crossed in 1 ms at 350 km/h) and the deflection there is 0.
//
// Discrete update, one sample T = samplePeriod(): step(F, x) takes the force
// sample F_k at x_k (t_k) and advances every mode i from t_k to t_k+1 by
//
//   [q_i; q̇_i](k+1) = Phi_i [q_i; q̇_i](k) + Gamma_i P_i(k),  P_i(k) = phi_n(x_k) F_k
//
// with the 2x2 Phi_i and 2x1 Gamma_i precomputed per mode for the chosen
// integrator (per mode: C = 2 zeta omega_n M_n, K = omega_n^2 M_n):
//   zoh          Phi = exp(A T), Gamma = (int_0^T exp(A s) ds) B, A = [0 1;
//                -omega^2 -2 zeta omega], B = [0; 1/M_n] (closed form,
//                underdamped): the exact response to P held over [t_k, t_k+1).
//   chen-ricles  a_k = (P_k - C q̇_k - K q_k)/M_n, alpha = 4 (4M + 2TC + T^2 K)^-1 M,
//                q̇_k+1 = q̇_k + T alpha a_k, q_k+1 = q_k + T q̇_k + T^2 alpha a_k
//                (Chen & Ricles; docs/MODEL.md section 7).
//   newmark      average acceleration (gamma = 1/2, beta = 1/4) with the force
//                held, F_k+1 = F_k: q_k+1 = q_k + T q̇_k + T^2/4 (a_k + a_k+1),
//                q̇_k+1 = q̇_k + T/2 (a_k + a_k+1), M a_k+1 = P_k - C q̇_k+1 - K q_k+1.
// The acceleration a_k is evaluated from the equation of motion with the new
// force sample, so all three are linear maps of (q, q̇, P): the state is
// (q, q̇) alone (a run can be reset and replayed from it) and the three share
// one allocation-free step.
//
// Timing contract. zoh and newmark hold F_k over the sample, so against a
// continuously varying force (a moving load) their response lags by about
// T/2 (first order in T; pass the position at t_k + T/2 to centre the hold).
// chen-ricles uses F_k as the force at the instant t_k in its explicit
// displacement update, its native RTHS form, and follows a continuously
// varying force without that delay (0.03 % of the static deflection at
// T = 1 ms, alpha = 0.5, tests/test_bridge.cpp). chen-ricles and newmark have
// the trapezoidal rule's eigenvalues: no numerical damping, period errors
// (about (omega_n T)^2 / 12) for modes with omega_n T not small; zoh has none
// and is exact for a force that really is held (the table's sampled F_I).
//
// References: C. Chen, J. M. Ricles, "Development of direct integration
// algorithms for structural dynamics using discrete control theory",
// J. Eng. Mech. 134(8), 2008; N. M. Newmark, "A method of computation for
// structural dynamics", J. Eng. Mech. Div. 85(3), 1959; L. Fryba, Vibration
// of Solids and Structures under Moving Loads, 1972 (MovingLoad.h).
//
// State layout: modal index i = span * N + (n - 1) (span-major); ModalState
// holds q_i [m] and q̇_i [m/s] (q_n multiplies the dimensionless phi_n).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "BridgeParams.h"

namespace vrths {

/// A point on a span: its index (0-based) and local x from its left support [m].
struct SpanPoint {
    int span = 0;
    double x = 0.0;  // [m]
};

/// Modal coordinates of all spans, modal index i = span * N + (n - 1).
struct ModalState {
    Eigen::VectorXd q;     // modal displacements q_i [m]
    Eigen::VectorXd qdot;  // modal velocities q̇_i [m/s]
};

class ModalBridge {
public:
    /// Validates params (ConfigError naming the key) and precomputes the
    /// discretization for samplePeriod [s] (> 0, else std::invalid_argument).
    /// The bridge starts at rest (q = q̇ = 0).
    ModalBridge(const BridgeParams& params, double samplePeriod);

    const BridgeParams& params() const { return m_params; }

    // --- geometry -----------------------------------------------------------
    int numSpans() const { return m_params.numSpans(); }
    int modesPerSpan() const { return m_params.modesPerSpan; }
    int numModes() const { return numSpans() * modesPerSpan(); }
    double spanLength(int span) const;                             // L_k [m]
    double spanStart(int span) const;                              // global x of the left support [m]
    double totalLength() const { return m_params.totalLength(); }  // [m]
    /// The span under global position x [m] and the local x there; nullopt on
    /// a gap or off the bridge. A support point belongs to its span (where
    /// gap = 0 the shared support goes to the left span; phi_n = 0 there).
    std::optional<SpanPoint> spanAt(double xGlobal) const;

    // --- modes (n = mode number 1..N, span = 0..K-1) --------------------------
    int modeIndex(int span, int n) const;                    // i = span * N + n - 1
    double naturalFrequency(int span, int n) const;          // omega_n [rad/s]
    double naturalFrequencyHz(int span, int n) const;        // omega_n / (2 pi) [Hz]
    std::vector<double> naturalFrequenciesHz() const;        // all modes, index i [Hz]
    double modalMass(int span) const;                        // M_n = m̄ L / 2 [kg]
    double modeShape(int span, int n, double xLocal) const;  // phi_n(x) [-]

    // --- discretization -------------------------------------------------------
    double samplePeriod() const { return m_dt; }  // T [s]
    BridgeIntegrator integrator() const { return m_params.integrator; }
    /// Recomputes Phi_i, Gamma_i for a new T [s] (> 0); allocation-free.
    void setSamplePeriod(double dt);
    /// Phi_i and Gamma_i of mode i (Gamma per unit generalized force [N]).
    Eigen::Matrix2d transitionMatrix(int i) const;
    Eigen::Vector2d inputVector(int i) const;

    // --- state ---------------------------------------------------------------
    const ModalState& getState() const { return m_state; }
    /// Mutable access (sizes must stay numModes()).
    ModalState& updState() { return m_state; }
    /// Bridge at rest. Idempotent.
    void reset();
    /// The static solution under F [N] at global x [m]: q_n = phi_n F /
    /// (M_n omega_n^2), q̇ = 0. Idempotent.
    void setStaticState(double F, double xGlobal);

    // --- loads ---------------------------------------------------------------
    /// Generalized forces P_i = phi_n(x) F [N] of a point force F [N]
    /// (downward positive) at global x [m]; zero for the other spans and
    /// everywhere when x is on a gap or off the bridge. P must have
    /// numModes() elements (allocation-free).
    void modalLoad(double F, double xGlobal, Eigen::Ref<Eigen::VectorXd> P) const;
    Eigen::VectorXd modalLoad(double F, double xGlobal) const;
    /// P_i += phi_n(x) F: accumulates the generalized forces of several
    /// point forces (a train's axles); allocation-free.
    void addModalLoad(double F, double xGlobal, Eigen::Ref<Eigen::VectorXd> P) const;

    // --- time stepping (allocation-free) -------------------------------------
    /// Advances all modes over one sample T with the force sample F [N] at
    /// global x [m] (timing contract in the header comment).
    void step(double F, double xGlobal);
    /// Advances all modes over one sample T with the generalized forces P
    /// (numModes() elements, e.g. summed by addModalLoad) held.
    void stepWithModalLoad(const Eigen::Ref<const Eigen::VectorXd>& P);
    /// As step(F, x), after setSamplePeriod(dt) when dt differs from T.
    void step(double F, double xGlobal, double dt);

    // --- outputs -------------------------------------------------------------
    /// Deflection w(x) [m], downward positive, of the current state; 0 on a
    /// gap or off the bridge.
    double deflectionAt(double xGlobal) const;
    /// The same for given modal displacements q (numModes() elements).
    double deflectionAt(const Eigen::VectorXd& q, double xGlobal) const;
    /// w(L_k / 2) of span k [m].
    double midspanDeflection(int span) const;
    std::vector<double> midspanDeflections() const;

private:
    void checkSpan(int span) const;
    void discretize();

    BridgeParams m_params;
    double m_dt = 0.0;
    std::vector<double> m_start;      // spanStart(k) [m]
    std::vector<double> m_omega;      // omega_i [rad/s]
    std::vector<double> m_modalMass;  // M_i [kg]
    // Per-mode discrete update, [q;q̇]+ = [a11 a12; a21 a22][q;q̇] + [b1; b2] P.
    std::vector<double> m_a11, m_a12, m_a21, m_a22, m_b1, m_b2;
    ModalState m_state;
};

}  // namespace vrths
