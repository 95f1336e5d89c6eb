#pragma once
// ModalBridge: the numerical substructure of the RTHS, a bridge of K simply
// supported Euler-Bernoulli spans by modal superposition, loaded by moving
// point forces (docs/MODEL.md section 7: phi_n, omega_n, M_n, the modal
// equations and the three integrators). Plain C++/Eigen: nothing here
// includes Simbody.
//
// Sign convention: F is positive downward (F_I of Eq. 12 is the weight plus
// the inertia forces, downward positive) and so are q_n and the deflection
// w: a positive F gives a positive (downward) w. The track deformation under
// the wheel, y = w(x_v), is therefore a downward displacement; code that
// drives the table with an upward-positive displacement flips the sign once,
// at that boundary.
//
// Geometry: global x is measured along the track from the left support of
// the first span; span k starts at sum_{i<k} (L_i + gap). On a gap or off
// the bridge there is no span: the force loads no mode (the 0.1 m gap is
// crossed in 1 ms at 350 km/h) and the deflection there is 0.
//
// Discrete update, one sample T = samplePeriod(): every mode i advances by
//   [q_i; q̇_i](k+1) = Phi_i [q_i; q̇_i](k) + Gamma_i P_i(k),  P_i(k) = phi_n(x_k) F_k,
// the 2x2 Phi_i and 2x1 Gamma_i precomputed per mode for the integrator
// (zoh: the exact hold; chen-ricles and newmark: their one-step maps, all
// three linear in (q, q̇, P)), so the state is (q, q̇) alone and the three
// share one allocation-free step.
//
// Timing contract. zoh and newmark hold F_k over the sample, so against a
// continuously varying force (a moving load) their response lags by about
// T/2 (pass the position at t_k + T/2 to centre the hold). chen-ricles uses
// F_k as the force at the instant t_k, its native RTHS form, and follows a
// continuously varying force without that delay (0.03 % of the static
// deflection at T = 1 ms, alpha = 0.5, tests/test_bridge.cpp). zoh is exact
// for a force that really is held (the table's sampled F_I).
//
// References: C. Chen, J. M. Ricles, "Development of direct integration
// algorithms for structural dynamics using discrete control theory",
// J. Eng. Mech. 134(8), 2008; N. M. Newmark, "A method of computation for
// structural dynamics", J. Eng. Mech. Div. 85(3), 1959.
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

/// One mode's discrete update [q;q̇]+ = [a11 a12; a21 a22][q;q̇] + [b1; b2] P.
struct ModalStepCoefficients {
    double a11, a12, a21, a22, b1, b2;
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
    int modeIndex(int span, int n) const;              // i = span * N + n - 1
    double naturalFrequency(int span, int n) const;    // omega_n [rad/s]
    std::vector<double> naturalFrequenciesHz() const;  // all modes, index i [Hz]
    double modalMass(int span) const;                  // M_n = m̄ L / 2 [kg]

    // --- discretization -------------------------------------------------------
    double samplePeriod() const { return m_dt; }  // T [s]
    BridgeIntegrator integrator() const { return m_params.integrator; }
    /// Recomputes Phi_i, Gamma_i for a new T [s] (> 0); allocation-free.
    void setSamplePeriod(double dt);
    /// Phi_i and Gamma_i of mode i (Gamma per unit generalized force [N]).
    const ModalStepCoefficients& stepCoefficients(int i) const { return m_step.at(size_t(i)); }

    // --- state ---------------------------------------------------------------
    const ModalState& getState() const { return m_state; }
    /// Mutable access (sizes must stay numModes()).
    ModalState& updState() { return m_state; }

    // --- loads ---------------------------------------------------------------
    /// P_i += phi_n(x) F: the generalized forces [N] of a point force F [N]
    /// (downward positive) at global x [m], added to P (numModes()
    /// elements); nothing for the other spans and nothing when x is on a
    /// gap or off the bridge. Accumulates several point forces (a train's
    /// axles); allocation-free.
    void addModalLoad(double F, double xGlobal, Eigen::Ref<Eigen::VectorXd> P) const;

    // --- time stepping (allocation-free) -------------------------------------
    /// Advances all modes over one sample T with the force sample F [N] at
    /// global x [m] (timing contract in the header comment).
    void step(double F, double xGlobal);
    /// Advances all modes over one sample T with the generalized forces P
    /// (numModes() elements, e.g. summed by addModalLoad) held.
    void stepWithModalLoad(const Eigen::Ref<const Eigen::VectorXd>& P);

    // --- outputs -------------------------------------------------------------
    /// Deflection w(x) [m], downward positive, of the current state; 0 on a
    /// gap or off the bridge.
    double deflectionAt(double xGlobal) const;
    /// The same for given modal displacements q (numModes() elements).
    double deflectionAt(const Eigen::VectorXd& q, double xGlobal) const;
    /// w(L_k / 2) of span k [m].
    double midspanDeflection(int span) const;

private:
    void checkSpan(int span) const;
    /// Throws std::invalid_argument unless size is numModes().
    void checkSize(const char* what, long size) const;
    void discretize();

    BridgeParams m_params;
    double m_dt = 0.0;
    std::vector<double> m_start;                // spanStart(k) [m]
    std::vector<double> m_omega;                // omega_i [rad/s]
    std::vector<ModalStepCoefficients> m_step;  // per mode
    Eigen::VectorXd m_P;                        // step(F, x)'s generalized forces (scratch)
    ModalState m_state;
};

}  // namespace vrths
