// The bridge (numerical substructure, docs/MODEL.md sections 7, 8, 10): modal
// frequencies, static deflection, the moving constant force, the exactness
// and timing of the zero-order-hold step, the three integrators, the track
// irregularity, and its parameters. Every comparison names its independent
// result: Euler-Bernoulli formulas and beam tables (statics), Fryba's series
// and the docs/MODEL.md section 8 table (moving force), the matrix exponential
// and the complex-exponential solution of a damped oscillator (zoh), the
// closed-form and quadrature band integral of the German spectrum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <random>
#include <unsupported/Eigen/FFT>
#include <unsupported/Eigen/MatrixFunctions>

#include "MovingLoad.h"
#include "TestSupport.h"
#include "bridge/BridgeParams.h"
#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A Config with the bridge and irregularity keys declared (idempotent).
Config bridgeConfig() {
    declareBridgeParameters();
    return Config();
}

std::string errorOf(const std::function<void()>& f) { return test::configErrorOf(f); }

/// The variance of an irregularity's sample, sum_k a_k^2 / 2 [m^2].
double sampleVariance(const TrackIrregularity& z) {
    double v = 0.0;
    for (double a : z.amplitudes()) v += 0.5 * a * a;
    return v;
}

/// f_n = omega_n / (2 pi) of span k's mode n [Hz].
double frequencyHz(const ModalBridge& b, int k, int n) { return b.naturalFrequency(k, n) / (2.0 * kPi); }

/// The generalized forces P_i = phi_n(x) F of one point force [N].
Eigen::VectorXd modalLoadOf(const ModalBridge& b, double F, double x) {
    Eigen::VectorXd P = Eigen::VectorXd::Zero(b.numModes());
    b.addModalLoad(F, x, P);
    return P;
}

/// The static solution under F [N] at x [m]: q_n = phi_n F / (M_n omega_n^2), q' = 0.
void setStaticState(ModalBridge& b, double F, double x) {
    b.updState().q = modalLoadOf(b, F, x);
    for (int k = 0; k < b.numSpans(); ++k)
        for (int n = 1; n <= b.modesPerSpan(); ++n)
            b.updState().q[b.modeIndex(k, n)] /= b.modalMass(k) * std::pow(b.naturalFrequency(k, n), 2);
    b.updState().qdot.setZero();
}

/// Mode i's discrete update [q; q']+ = Phi [q; q'] + Gamma P.
Eigen::Matrix2d transitionMatrix(const ModalBridge& b, int i) {
    const ModalStepCoefficients& k = b.stepCoefficients(i);
    Eigen::Matrix2d Phi;
    Phi << k.a11, k.a12, k.a21, k.a22;
    return Phi;
}
Eigen::Vector2d inputVector(const ModalBridge& b, int i) {
    return Eigen::Vector2d(b.stepCoefficients(i).b1, b.stepCoefficients(i).b2);
}

/// One 66 m default-girder span, undamped, 10 modes: Fryba's beam.
BridgeParams frybaBeam(BridgeIntegrator integrator) {
    BridgeParams p;
    p.spans = {66.0};
    p.dampingRatio = 0.0;
    p.modesPerSpan = 10;
    p.integrator = integrator;
    return p;
}

struct Crossing {
    double maxRatio = 0;  // max over the samples of w(L/2) / (P L^3 / 48 EI)
    double maxError = 0;  // max |w(L/2, t_k) - Fryba(L/2, t_k - lag)| / (P L^3 / 48 EI)
};

/// Runs the force P across the span at speed v (samples k = 0.. while the
/// force is on the span; the force sample of step k sits at v (t_k + offset))
/// and compares the midspan deflection at t_k+1 with Fryba's series at t_k+1 - lag.
Crossing runCrossing(const BridgeParams& p, double alpha, double dt, double offset, double lag) {
    const double L = p.spans[0], P = 1e5;
    const double v = FrybaMovingForce::speedForAlpha(alpha, L, p.flexuralRigidity, p.massPerLength);
    const FrybaMovingForce fryba(L, p.flexuralRigidity, p.massPerLength, P, v, 200);
    ModalBridge bridge(p, dt);
    Crossing c;
    const long n = long(std::floor(fryba.crossingTime() / dt));
    for (long k = 0; k < n; ++k) {
        bridge.step(P, v * (k * dt + offset));
        const double t = (k + 1) * dt, w = bridge.midspanDeflection(0);
        c.maxRatio = std::max(c.maxRatio, w / fryba.staticMidspan());
        c.maxError =
            std::max(c.maxError, std::abs(w - fryba.deflection(0.5 * L, t - lag)) / fryba.staticMidspan());
    }
    return c;
}

// docs/MODEL.md section 8: alpha -> max midspan deflection / (P L^3 / 48 EI).
const std::vector<std::pair<double, double>> kFrybaTable{
    {0.05, 1.048}, {0.10, 1.097}, {0.20, 1.065}, {0.30, 1.411}, {0.50, 1.705}, {0.615, 1.732}, {0.75, 1.702}};

const std::vector<BridgeIntegrator> kIntegrators{BridgeIntegrator::Zoh, BridgeIntegrator::ChenRicles,
                                                 BridgeIntegrator::Newmark};

}  // namespace

// --- parameters -------------------------------------------------------------

TEST(BridgeParams, DefaultsAreTheChosenBridgeOfModelSection7) {
    const Config cfg = bridgeConfig();
    const BridgeParams b = BridgeParams::fromConfig(cfg);
    EXPECT_EQ(b.spans, (std::vector<double>{66, 66, 66}));
    EXPECT_DOUBLE_EQ(b.gap, 0.1);
    EXPECT_NEAR(b.totalLength(), 198.2, 1e-12);  // the paper's bridge length
    EXPECT_DOUBLE_EQ(b.spanStart(2), 132.2);
    EXPECT_DOUBLE_EQ(b.flexuralRigidity, 1.1e12);
    EXPECT_DOUBLE_EQ(b.massPerLength, 35000);
    EXPECT_DOUBLE_EQ(b.dampingRatio, 0.02);
    EXPECT_EQ(b.modesPerSpan, 10);
    EXPECT_EQ(b.integrator, BridgeIntegrator::Zoh);
    const TrackIrregularityParams r = TrackIrregularityParams::fromConfig(cfg);
    EXPECT_EQ(r.kind, IrregularityKind::None);
    EXPECT_DOUBLE_EQ(r.minWavelength, 1.5);
    EXPECT_DOUBLE_EQ(r.maxWavelength, 120);
    EXPECT_EQ(r.components, 1000);
    EXPECT_EQ(r.seed, (unsigned long)cfg.getInt("run.seed"));
    // Declaring twice is harmless.
    declareBridgeParameters();
    EXPECT_NE(findParameter("bridge.integrator"), nullptr);
}

TEST(BridgeParams, BadValuesNameKeyAndValue) {
    struct Case {
        std::string key, value, mustContain;
    };
    const std::vector<Case> cases{
        {"bridge.spans", "66,-1,66", "'66,-1,66' for bridge.spans"},
        {"bridge.spans", "0", "'0' for bridge.spans"},
        {"bridge.spans", "", "'' for bridge.spans"},
        {"bridge.gap", "-0.1", "'-0.1' for bridge.gap"},
        {"bridge.EI", "0", "'0' for bridge.EI"},
        {"bridge.EI", "-1e12", "'-1e12' for bridge.EI"},
        {"bridge.mass_per_length", "0", "'0' for bridge.mass_per_length"},
        {"bridge.damping_ratio", "-0.01", "'-0.01' for bridge.damping_ratio"},
        {"bridge.damping_ratio", "1", "'1' for bridge.damping_ratio"},
        {"bridge.damping_ratio", "1.5", "'1.5' for bridge.damping_ratio"},
        {"bridge.modes", "0", "'0' for bridge.modes"},
        {"bridge.modes", "2.5", "'2.5' for bridge.modes"},
        {"bridge.integrator", "rk4", "'rk4' for bridge.integrator"},
        {"irregularity", "french", "'french' for irregularity"},
        {"irregularity.min_wavelength", "0", "'0' for irregularity.min_wavelength"},
        {"irregularity.max_wavelength", "-120", "'-120' for irregularity.max_wavelength"},
        {"irregularity.min_wavelength", "120", "'120' for irregularity.min_wavelength"},  // min >= max
        {"irregularity.max_wavelength", "1", "irregularity.min_wavelength"},              // min >= max
        {"irregularity.components", "0", "'0' for irregularity.components"},
    };
    for (const auto& c : cases) {
        const std::string err = errorOf([&] {
            Config cfg = bridgeConfig();
            cfg.set(c.key, c.value);
            BridgeParams::fromConfig(cfg);
            TrackIrregularityParams::fromConfig(cfg);
        });
        EXPECT_NE(err.find(c.mustContain), std::string::npos) << c.key << "=" << c.value << " -> " << err;
        EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    }
    // A struct built in code is validated by ModalBridge too.
    BridgeParams p;
    p.modesPerSpan = 0;
    EXPECT_NE(errorOf([&] { ModalBridge(p, 1e-3); }).find("bridge.modes"), std::string::npos);
    p = BridgeParams();
    p.dampingRatio = 1.0;
    EXPECT_NE(errorOf([&] { ModalBridge(p, 1e-3); }).find("'1' for bridge.damping_ratio"), std::string::npos);
    EXPECT_THROW(ModalBridge(BridgeParams(), 0.0), std::invalid_argument);
}

// --- geometry, modes, loads -------------------------------------------------

TEST(BridgeGeometry, SpanAtFindsSpansGapsAndTheEnds) {
    const ModalBridge b(BridgeParams(), 1e-3);
    EXPECT_NEAR(b.totalLength(), 198.2, 1e-12);
    const auto on = [&](double x, int span, double local) {
        const auto at = b.spanAt(x);
        ASSERT_TRUE(at.has_value()) << x;
        EXPECT_EQ(at->span, span) << x;
        EXPECT_NEAR(at->x, local, 1e-12) << x;
    };
    on(0.0, 0, 0.0);
    on(33.0, 0, 33.0);
    on(66.0, 0, 66.0);
    on(66.1, 1, 0.0);
    on(100.0, 1, 33.9);
    on(132.2, 2, 0.0);
    on(198.2, 2, 66.0);
    for (double x : {-0.01, 66.05, 132.15, 198.21, 1e4}) EXPECT_FALSE(b.spanAt(x).has_value()) << x;
    EXPECT_EQ(b.deflectionAt(66.05), 0.0);
}

TEST(BridgeModes, NaturalFrequenciesFollowEulerBernoulli) {
    BridgeParams p;
    p.spans = {66.0, 40.0, 25.0};
    p.modesPerSpan = 30;
    const ModalBridge b(p, 1e-3);
    const std::vector<double> all = b.naturalFrequenciesHz();
    ASSERT_EQ(all.size(), 90u);
    for (int k = 0; k < 3; ++k)
        for (int n = 1; n <= 30; ++n) {
            // f_n = (n pi / L)^2 sqrt(EI / m̄) / (2 pi), docs/MODEL.md section 7
            const double expected = std::pow(n * kPi / p.spans[size_t(k)], 2) *
                                    std::sqrt(p.flexuralRigidity / p.massPerLength) / (2 * kPi);
            EXPECT_NEAR(frequencyHz(b, k, n), expected, 1e-12 * expected) << k << " " << n;
            EXPECT_DOUBLE_EQ(all[size_t(b.modeIndex(k, n))], frequencyHz(b, k, n));
        }
    EXPECT_DOUBLE_EQ(b.modalMass(1), 35000 * 40.0 / 2);
    // The default 66 m span: f1 = 2.0216 Hz (docs/MODEL.md: "f1 ~ 2.0 Hz").
    const ModalBridge d(BridgeParams(), 1e-3);
    EXPECT_NEAR(frequencyHz(d, 0, 1), 2.0216, 1e-4);
    EXPECT_NEAR(frequencyHz(d, 2, 10), 100 * frequencyHz(d, 2, 1), 1e-9);
}

TEST(BridgeModes, ModalLoadIsModeShapeTimesForceOnTheLoadedSpanOnly) {
    BridgeParams p;
    p.modesPerSpan = 30;
    const ModalBridge b(p, 1e-3);
    const double F = 5e4;
    for (double x : {0.0, 0.37, 17.0, 33.0, 65.99, 66.1, 99.0, 150.0, 198.2}) {
        const Eigen::VectorXd P = modalLoadOf(b, F, x);
        const auto at = b.spanAt(x);
        ASSERT_TRUE(at.has_value());
        for (int k = 0; k < 3; ++k)
            for (int n = 1; n <= 30; ++n) {
                const double expected =
                    k == at->span ? F * std::sin(n * kPi * at->x / 66.0) : 0.0;  // phi_n(x) F
                EXPECT_NEAR(P[b.modeIndex(k, n)], expected, 1e-11 * F) << x << " " << k << " " << n;
            }
    }
    EXPECT_EQ(modalLoadOf(b, F, 66.05).norm(), 0.0);  // on a gap
    EXPECT_EQ(modalLoadOf(b, F, -3.0).norm(), 0.0);   // on the approach
}

// --- statics ----------------------------------------------------------------

TEST(BridgeStatic, MidspanDeflectionUnderMidspanLoadConvergesToPL3Over48EI) {
    const double P = 1e5, L = 66.0, EI = 1.1e12;
    const double exact = P * L * L * L / (48 * EI);  // simply supported beam, load at midspan
    double previousError = 1.0;
    for (int modes : {1, 3, 5, 10, 30}) {
        BridgeParams p;
        p.modesPerSpan = modes;
        ModalBridge b(p, 1e-3);
        setStaticState(b, P, 66.1 + 33.0);  // midspan of the middle span
        const double error = std::abs(b.midspanDeflection(1) / exact - 1);
        EXPECT_LT(error, previousError + 1e-15) << modes;  // converges (odd modes only add)
        previousError = error;
        if (modes == 1) EXPECT_NEAR(error, 1 - 96 / std::pow(kPi, 4), 1e-9);  // one term: 96/pi^4
        if (modes >= 10) EXPECT_LT(error, 2e-4) << modes;  // 0.5 % asked; measured 1.6e-4 at 10 modes
        EXPECT_EQ(b.midspanDeflection(0), 0.0);            // spans are uncoupled
        EXPECT_EQ(b.midspanDeflection(2), 0.0);
    }
}

TEST(BridgeStatic, DeflectionLineUnderAnOffCentreLoadMatchesTheBeamFormula) {
    // Load P at a from the left support, b = L - a: for x <= a,
    // w = P b x (L^2 - b^2 - x^2) / (6 L EI) (simply supported beam tables).
    BridgeParams p;
    p.spans = {66.0};
    p.modesPerSpan = 30;
    ModalBridge bridge(p, 1e-3);
    const double P = 1e5, L = 66.0, EI = 1.1e12, a = 0.3 * L, b = L - a;
    setStaticState(bridge, P, a);
    const double wLoad = P * a * a * b * b / (3 * EI * L);
    for (double x : {5.0, 10.0, a}) {
        const double expected = P * b * x * (L * L - b * b - x * x) / (6 * L * EI);
        EXPECT_NEAR(bridge.deflectionAt(x), expected, 2e-3 * wLoad) << x;
    }
    for (double x : {30.0, 50.0, 60.0}) {  // mirror formula for x >= a
        const double xr = L - x;
        const double expected = P * a * xr * (L * L - a * a - xr * xr) / (6 * L * EI);
        EXPECT_NEAR(bridge.deflectionAt(x), expected, 2e-3 * wLoad) << x;
    }
    EXPECT_GT(bridge.deflectionAt(a), 0.0);  // downward positive for a downward force
}

TEST(BridgeStatic, EveryIntegratorSettlesToTheStaticSolutionUnderAHeldForce) {
    for (BridgeIntegrator integrator : kIntegrators) {
        BridgeParams p;
        p.integrator = integrator;
        ModalBridge b(p, 1e-3);
        ModalBridge statics(p, 1e-3);
        const double F = 5e4, x = 66.1 + 20.0;
        setStaticState(statics, F, x);
        for (int k = 0; k < 60000; ++k) b.step(F, x);  // 60 s: e^-(zeta w1 t) = 4e-7
        EXPECT_NEAR(b.deflectionAt(x) / statics.deflectionAt(x), 1.0, 1e-5) << integratorName(integrator);
        EXPECT_NEAR((b.getState().q - statics.getState().q).norm() / statics.getState().q.norm(), 0, 1e-5);
    }
}

// --- the zero-order-hold step -------------------------------------------------

TEST(BridgeZoh, StepMatricesAreTheMatrixExponentialOfEveryMode) {
    // Van Loan: exp([A B; 0 0] T) = [Phi Gamma; 0 1], by Eigen's matrix
    // exponential, for the balanced state y = [q, q̇/w] and input u = P/(M w^2)
    // (all entries of the augmented matrix O(w); the raw [0 1; -w^2 ..] is
    // too badly scaled for Pade with scaling and squaring at w T >> 1):
    //   y' = w [0 1 0; -1 -2 zeta 1] [y; u].
    BridgeParams p;
    p.modesPerSpan = 30;
    p.spans = {66.0, 30.0};
    for (double dt : {1e-3, 1e-2}) {
        const ModalBridge b(p, dt);
        for (int k = 0; k < 2; ++k)
            for (int n = 1; n <= 30; ++n) {
                const int i = b.modeIndex(k, n);
                const double w = b.naturalFrequency(k, n), M = b.modalMass(k), z = p.dampingRatio;
                Eigen::Matrix3d aug;
                aug << 0, 1, 0, -1, -2 * z, 1, 0, 0, 0;
                const Eigen::Matrix3d E = (aug * (w * dt)).exp();
                const Eigen::Matrix2d Phi = transitionMatrix(b, i);
                const Eigen::Vector2d Gamma = inputVector(b, i);
                EXPECT_NEAR(Phi(0, 0), E(0, 0), 1e-12) << i;
                EXPECT_NEAR(Phi(0, 1) * w, E(0, 1), 1e-12) << i;
                EXPECT_NEAR(Phi(1, 0) / w, E(1, 0), 1e-12) << i;
                EXPECT_NEAR(Phi(1, 1), E(1, 1), 1e-12) << i;
                EXPECT_NEAR(Gamma(0) * M * w * w, E(0, 2), 1e-12) << i;
                EXPECT_NEAR(Gamma(1) * M * w, E(1, 2), 1e-12) << i;
            }
    }
}

TEST(BridgeZoh, StepsAreTheExactFreePlusForcedResponseToAHeldForce) {
    // One mode (L = 66 m, n = 1) with damping 5 %, started from q0, v0, under
    // F held at midspan (phi_1 = 1). Independent result: the complex-
    // exponential solution q(t) = q_s + Re(C e^(lambda t)), lambda =
    // -zeta w + i w sqrt(1 - zeta^2), with C from q(0) - q_s and q̇(0).
    BridgeParams p;
    p.spans = {66.0};
    p.modesPerSpan = 1;
    p.dampingRatio = 0.05;
    const double dt = 2e-3, F = 8e4, q0 = 3e-4, v0 = -2e-3;
    ModalBridge b(p, dt);
    const double w = b.naturalFrequency(0, 1), M = b.modalMass(0), qs = F / (M * w * w);
    const std::complex<double> lambda(-p.dampingRatio * w,
                                      w * std::sqrt(1 - p.dampingRatio * p.dampingRatio));
    const double cr = q0 - qs, ci = (lambda.real() * cr - v0) / lambda.imag();
    const std::complex<double> C(cr, ci);
    const auto q = [&](double t) { return qs + (C * std::exp(lambda * t)).real(); };
    const auto v = [&](double t) { return (lambda * C * std::exp(lambda * t)).real(); };
    ASSERT_NEAR(q(0), q0, 1e-15);
    ASSERT_NEAR(v(0), v0, 1e-15);

    b.updState().q[0] = q0;
    b.updState().qdot[0] = v0;
    b.step(F, 33.0);  // the force acts from the step it is given
    EXPECT_NEAR(b.getState().q[0], q(dt), 1e-12 * std::abs(q0));
    EXPECT_NEAR(b.getState().qdot[0], v(dt), 1e-12 * std::abs(v0));
    for (int k = 1; k < 2000; ++k) b.step(F, 33.0);  // 4 s, 8 periods: no accumulated error
    EXPECT_NEAR(b.getState().q[0], q(2000 * dt), 1e-10 * std::abs(q0));
    EXPECT_NEAR(b.getState().qdot[0], v(2000 * dt), 1e-10 * std::abs(v0));

    // From rest, the first step's response is Gamma P; a force on no span, or
    // F = 0, leaves a bridge at rest at rest.
    b.updState().q.setZero();
    b.updState().qdot.setZero();
    b.step(F, 33.0);
    EXPECT_NEAR(b.getState().q[0], qs * (1 - transitionMatrix(b, 0)(0, 0)), 1e-15);
    EXPECT_GT(b.getState().q[0], 0.0);
    b.updState().q.setZero();
    b.updState().qdot.setZero();
    b.step(F, 70.0);
    b.step(0.0, 33.0);
    EXPECT_EQ(b.getState().q[0], 0.0);
    EXPECT_EQ(b.getState().qdot[0], 0.0);
    // A new dt re-discretizes: one step of 2 dt equals two steps of dt.
    ModalBridge one(p, dt), two(p, dt);
    one.setSamplePeriod(2 * dt);
    one.step(F, 33.0);
    two.step(F, 33.0);
    two.step(F, 33.0);
    EXPECT_NEAR(one.getState().q[0], two.getState().q[0], 1e-12 * std::abs(two.getState().q[0]));
    EXPECT_DOUBLE_EQ(one.samplePeriod(), 2 * dt);
}

// --- Chen-Ricles and Newmark ----------------------------------------------------

TEST(BridgeIntegrators, NewmarkIsTheTrapezoidalRuleAndChenRiclesSharesItsEigenvalues) {
    // Independent results: Newmark average acceleration with the force held
    // is the trapezoidal rule on x' = A x + B P: Phi = (I - AT/2)^-1 (I + AT/2),
    // Gamma = (I - AT/2)^-1 B T. Chen-Ricles has the trapezoidal rule's
    // characteristic equation (Chen & Ricles 2008): the same eigenvalues,
    // undamped |lambda| = 1 and arg lambda = 2 atan(w T / 2) at any w T.
    for (double zeta : {0.0, 0.05})
        for (double dt : {1e-3, 1e-2}) {
            BridgeParams p;
            p.spans = {66.0};
            p.modesPerSpan = 30;
            p.dampingRatio = zeta;
            p.integrator = BridgeIntegrator::Newmark;
            const ModalBridge nm(p, dt);
            p.integrator = BridgeIntegrator::ChenRicles;
            const ModalBridge cr(p, dt);
            const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
            for (int n = 1; n <= 30; ++n) {
                const int i = nm.modeIndex(0, n);
                const double w = nm.naturalFrequency(0, n), M = nm.modalMass(0);
                Eigen::Matrix2d A;
                A << 0, 1, -w * w, -2 * zeta * w;
                const Eigen::Matrix2d left = (I - 0.5 * dt * A).inverse();
                const Eigen::Matrix2d Phi = left * (I + 0.5 * dt * A);
                const Eigen::Vector2d Gamma = left * Eigen::Vector2d(0, dt / M);
                const Eigen::Matrix2d PhiNm = transitionMatrix(nm, i);
                const Eigen::Vector2d GammaNm = inputVector(nm, i);
                EXPECT_NEAR(PhiNm(0, 0), Phi(0, 0), 1e-12) << n;  // balanced as in BridgeZoh
                EXPECT_NEAR(PhiNm(0, 1) * w, Phi(0, 1) * w, 1e-12) << n;
                EXPECT_NEAR(PhiNm(1, 0) / w, Phi(1, 0) / w, 1e-12) << n;
                EXPECT_NEAR(PhiNm(1, 1), Phi(1, 1), 1e-12) << n;
                EXPECT_NEAR(GammaNm(0) * M * w * w, Gamma(0) * M * w * w, 1e-12) << n;
                EXPECT_NEAR(GammaNm(1) * M * w, Gamma(1) * M * w, 1e-12) << n;
                // Eigenvalues of a real 2x2 matrix from its trace and determinant.
                const auto eig = [](const Eigen::Matrix2d& m) {
                    const std::complex<double> tr = m.trace(), det = m.determinant();
                    const std::complex<double> r = std::sqrt(tr * tr / 4.0 - det);
                    return std::pair<std::complex<double>, std::complex<double>>{tr / 2.0 + r, tr / 2.0 - r};
                };
                const auto [l1, l2] = eig(transitionMatrix(cr, i));
                const auto [t1, t2] = eig(Phi);
                EXPECT_NEAR(std::abs(l1 - t1) + std::abs(l2 - t2), 0.0, 1e-11) << n;
                if (zeta == 0.0) {
                    EXPECT_NEAR(std::abs(l1), 1.0, 1e-12) << n;
                    EXPECT_NEAR(std::abs(std::arg(l1)), 2 * std::atan(0.5 * w * dt), 1e-11) << n;
                }
            }
        }
}

// --- the moving constant force (docs/MODEL.md section 8) ----------------------------

TEST(BridgeMovingForce, FrybaSeriesReproducesTheModelTable) {
    for (const auto& [alpha, ratio] : kFrybaTable) {
        const double v = FrybaMovingForce::speedForAlpha(alpha, 66, 1.1e12, 35000);
        const FrybaMovingForce f(66, 1.1e12, 35000, 1e5, v, 200);
        EXPECT_NEAR(f.alpha(), alpha, 1e-12);
        EXPECT_NEAR(f.maxMidspanRatio(20000), ratio, 1e-3 * ratio) << alpha;  // the table's 4 digits
        EXPECT_NEAR(f.deflection(0.0, 0.3 * f.crossingTime()), 0.0, 1e-15);
    }
    // Slow crossing: quasi-static, w(L/2) with the force at midspan = P L^3 / 48 EI.
    const FrybaMovingForce slow(66, 1.1e12, 35000, 1e5, 1e-3, 400);
    EXPECT_NEAR(slow.deflection(33, 0.5 * slow.crossingTime()) / slow.staticMidspan(), 1.0, 1e-5);
}

TEST(BridgeMovingForce, MaxMidspanRatioMatchesTheFrybaTableForEveryIntegrator) {
    // 66 m, zeta = 0, 10 modes, T = 1 ms, force sample of step k at x(t_k).
    for (BridgeIntegrator integrator : kIntegrators)
        for (const auto& [alpha, ratio] : kFrybaTable) {
            const Crossing c = runCrossing(frybaBeam(integrator), alpha, 1e-3, 0.0, 0.0);
            EXPECT_NEAR(c.maxRatio, ratio, 0.01 * ratio) << integratorName(integrator) << " " << alpha;
            EXPECT_NEAR(c.maxRatio, ratio, 1e-3 * ratio) << integratorName(integrator) << " " << alpha;
        }
}

TEST(BridgeMovingForce, TimeHistoryFollowsFrybasSeriesWithTheTimingContract) {
    // Independent result: Fryba's series (200 terms). 66 m, zeta = 0, 10
    // modes, T = 1 ms. Errors in units of P L^3 / 48 EI; 10 modes alone
    // leave 1.6e-4 at midspan.
    const double T = 1e-3;
    for (const auto& [alpha, ratio] : kFrybaTable) {
        (void)ratio;
        // zoh and newmark hold the force sample over the step: with x(t_k)
        // the response is the continuous one delayed by T/2 ...
        for (BridgeIntegrator integrator : {BridgeIntegrator::Zoh, BridgeIntegrator::Newmark}) {
            const std::string tag = std::string(integratorName(integrator)) + " " + std::to_string(alpha);
            EXPECT_LT(runCrossing(frybaBeam(integrator), alpha, T, 0.0, 0.5 * T).maxError, 5e-4) << tag;
            // ... and the centred hold, x(t_k + T/2), follows it undelayed.
            EXPECT_LT(runCrossing(frybaBeam(integrator), alpha, T, 0.5 * T, 0.0).maxError, 5e-4) << tag;
        }
        // chen-ricles takes the sample as the force at t_k.
        EXPECT_LT(runCrossing(frybaBeam(BridgeIntegrator::ChenRicles), alpha, T, 0.0, 0.0).maxError, 5e-4)
            << alpha;
    }
    // The hold's delay is real: at alpha = 0.5 the undelayed comparison of
    // zoh with x(t_k) is off by 0.8 % (first order in T), halved at T/2.
    const double e1 = runCrossing(frybaBeam(BridgeIntegrator::Zoh), 0.5, T, 0.0, 0.0).maxError;
    const double e2 = runCrossing(frybaBeam(BridgeIntegrator::Zoh), 0.5, T / 2, 0.0, 0.0).maxError;
    EXPECT_GT(e1, 5e-3);
    EXPECT_LT(e1, 1.2e-2);
    EXPECT_NEAR(e2 / e1, 0.5, 0.05);
}

TEST(BridgeMovingForce, TheThreeIntegratorsAgreeOnTheDefaultBridgeAt350kmh) {
    // Default bridge (3 x 66 m, zeta 2 %, 10 modes), T = 1 ms, the quarter
    // vehicle's weight (4223.25 + 514 + 633.5) kg * 9.81 crossing at 350 km/h,
    // every integrator called alike (force sample at x(t_k)). Reference: zoh.
    // Measured: newmark 0.005 %, chen-ricles 0.27 % of the peak (the T/2 of
    // the hold, see the timing contract).
    const double v = 350 / 3.6, F = (4223.25 + 514 + 633.5) * 9.81, T = 1e-3;
    std::vector<std::vector<double>> midspans(3), underLoad(3);
    for (size_t j = 0; j < 3; ++j) {
        BridgeParams p;
        p.integrator = kIntegrators[j];
        ModalBridge b(p, T);
        const long n = long(std::ceil((b.totalLength() + 20.0) / v / T));
        for (long k = 0; k < n; ++k) {
            b.step(F, v * k * T);
            for (int s = 0; s < b.numSpans(); ++s) midspans[j].push_back(b.midspanDeflection(s));
            underLoad[j].push_back(b.deflectionAt(v * (k + 1) * T));
        }
    }
    const auto peak = [](const std::vector<double>& s) {
        double m = 0;
        for (double x : s) m = std::max(m, std::abs(x));
        return m;
    };
    const auto maxDiff = [](const std::vector<double>& a, const std::vector<double>& b) {
        double m = 0;
        for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
        return m;
    };
    const double peakMid = peak(midspans[0]), peakUnder = peak(underLoad[0]);
    EXPECT_GT(peakMid, 3e-4);                                      // 0.44 mm
    EXPECT_LT(maxDiff(midspans[2], midspans[0]), 1e-3 * peakMid);  // newmark
    EXPECT_LT(maxDiff(underLoad[2], underLoad[0]), 1e-3 * peakUnder);
    EXPECT_LT(maxDiff(midspans[1], midspans[0]), 5e-3 * peakMid);  // chen-ricles
    EXPECT_LT(maxDiff(underLoad[1], underLoad[0]), 5e-3 * peakUnder);
}

// --- track irregularity (docs/MODEL.md section 10) ----------------------------------

TEST(BridgeIrregularity, SpectrumIntegralIsTheQuadratureOfTheSpectrum) {
    // Closed form against composite Simpson over the default band.
    const double O1 = 2 * kPi / 120, O2 = 2 * kPi / 1.5;
    const int n = 200000;
    const double h = (O2 - O1) / n;
    const TrackSpectrum low = spectrumOf(IrregularityKind::GermanLow);
    double s = low.psd(O1) + low.psd(O2);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * low.psd(O1 + i * h);
    EXPECT_NEAR(low.variance(O1, O2), s * h / 3, 1e-9 * s * h / 3);
    // S_v at Omega_c: A_v Omega_c^2 / ((Omega_c^2 + Omega_r^2) 2 Omega_c^2).
    EXPECT_NEAR(spectrumOf(IrregularityKind::GermanHigh).psd(0.8246),
                1.08e-6 / (2 * (0.8246 * 0.8246 + 0.0206 * 0.0206)), 1e-18);
}

TEST(BridgeIrregularity, SampleVarianceAndPsdMatchTheGermanSpectrum) {
    TrackIrregularityParams p;
    p.kind = IrregularityKind::GermanLow;
    const TrackIrregularity z(p);
    const TrackSpectrum low = spectrumOf(IrregularityKind::GermanLow);
    const double bandVar = low.variance(2 * kPi / 120, 2 * kPi / 1.5);
    EXPECT_NEAR(z.bandVariance(), bandVar, 1e-12 * bandVar);
    EXPECT_NEAR(sampleVariance(z), bandVar, 1e-3 * bandVar);  // midpoint rule, measured 4.5e-4

    // Empirical variance and band powers of a 16.4 km record (dx = 0.25 m,
    // 2^16 points). Tolerances: the finite record (random-phase cross terms,
    // measured 0.4 %) and, per band, the 4.1e-3 rad/m cells straddling the band
    // edges (up to half a cell per edge; measured <= 2.6 % over seeds 1-5).
    const int N = 1 << 16;
    const double dx = 0.25;
    std::vector<double> s(N);
    double mean = 0;
    for (int i = 0; i < N; ++i) mean += (s[size_t(i)] = z.at(i * dx)) / N;
    double var = 0;
    for (double x : s) var += (x - mean) * (x - mean) / N;
    EXPECT_NEAR(var, bandVar, 0.03 * bandVar);
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> Z;
    fft.fwd(Z, s);
    const double dOmega = 2 * kPi / (N * dx);
    const std::vector<double> edges{1.5, 3, 6, 12, 25, 50, 120};  // wavelength bands [m]
    for (size_t b = 0; b + 1 < edges.size(); ++b) {
        const double O1 = 2 * kPi / edges[b + 1], O2 = 2 * kPi / edges[b];
        double power = 0;  // one-sided periodogram summed over the band
        for (int k = 1; k < N / 2; ++k)
            if (k * dOmega >= O1 && k * dOmega < O2) power += 2 * std::norm(Z[size_t(k)]) / (double(N) * N);
        const double expected = low.variance(O1, O2);
        EXPECT_NEAR(power, expected, 0.05 * expected) << edges[b] << "-" << edges[b + 1] << " m";
    }
    // High interference scales the spectrum by A_v.
    p.kind = IrregularityKind::GermanHigh;
    EXPECT_NEAR(sampleVariance(TrackIrregularity(p)) / sampleVariance(z), 1.08e-6 / 4.032e-7, 1e-12);
}

TEST(BridgeIrregularity, SameSeedSameProfileOtherSeedOtherProfile) {
    Config cfg = bridgeConfig();
    cfg.set("irregularity", "german-high");
    cfg.set("run.seed", "7");
    const TrackIrregularity a(TrackIrregularityParams::fromConfig(cfg));
    const TrackIrregularity b(TrackIrregularityParams::fromConfig(cfg));
    cfg.set("run.seed", "8");
    const TrackIrregularity c(TrackIrregularityParams::fromConfig(cfg));
    double diff = 0;
    for (double x : {0.0, 12.5, 66.0, 150.3}) {
        EXPECT_EQ(a.at(x), b.at(x)) << x;
        diff = std::max(diff, std::abs(a.at(x) - c.at(x)));
    }
    EXPECT_GT(diff, 0.1 * std::sqrt(sampleVariance(a)));
    EXPECT_EQ(a.phases(), b.phases());
    EXPECT_NE(a.phases(), c.phases());
    for (double phi : a.phases()) {
        EXPECT_GE(phi, 0.0);
        EXPECT_LT(phi, 2 * kPi);
    }
    // The profile's stream is not the sensor-noise stream (mt19937_64(run.seed)).
    std::mt19937_64 noise(7);
    EXPECT_NE(a.phases()[0], 2 * kPi * double(noise() >> 11) * 0x1.0p-53);
    // Kind none: no profile.
    const TrackIrregularity none(TrackIrregularityParams::fromConfig(bridgeConfig()));
    EXPECT_FALSE(none.active());
    EXPECT_EQ(none.at(10.0), 0.0);
}
