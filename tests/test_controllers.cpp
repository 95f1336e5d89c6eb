// Controller design pieces checked against independent results: a fine RK4
// integration (ZOH), the textbook Ackermann formula in long double, a direct
// closed-loop simulation (K_0), the Riccati equation written out here, the
// continuous transfer functions of Eqs. 6 and of the DOB, and the timing
// contract of Controller.h.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <string>

#include "controllers/Controller.h"
#include "controllers/DesignReport.h"
#include "controllers/DiscreteFilter.h"
#include "controllers/DobController.h"
#include "controllers/DrcController.h"
#include "controllers/KalmanFilter.h"
#include "controllers/LinearModel.h"
#include "controllers/OuterLoop.h"
#include "controllers/PolePlacement.h"
#include "models/Text.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kPaperLikePoles = "-111.07+111.07j,-111.07-111.07j,-376.99";

/// A configuration with every controller's parameters declared.
Config defaultConfig() {
    ControllerRegistry::instance();
    return Config();
}

ControllerContext contextFor(const Config& cfg, double Ts = 1e-3) {
    return controllerContext(cfg.getString("controller"), cfg, Ts);
}

/// Classical RK4 of x' = A x + B u over h with n steps, u held.
Eigen::Vector3d rk4(const Eigen::Matrix3d& A, const Eigen::Vector3d& B, Eigen::Vector3d x, double u, double h,
                    int n) {
    const double dt = h / n;
    auto f = [&](const Eigen::Vector3d& s) -> Eigen::Vector3d { return A * s + B * u; };
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2),
                              k4 = f(x + dt * k3);
        x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
}

/// Relative error of b against a, elementwise scaled by |a|.
double relError(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    double e = 0;
    for (int i = 0; i < 3; ++i) e = std::max(e, std::abs(a[i] - b[i]) / std::max(std::abs(a[i]), 1e-300));
    return e;
}

void expectConfigError(const std::string& text, const std::string& reasonPart) {
    try {
        parsePoleList("outer.poles", text, 3);
        ADD_FAILURE() << "no ConfigError for '" << text << "'";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "outer.poles") << text;
        const std::string what = e.what();
        EXPECT_NE(what.find("outer.poles"), std::string::npos) << what;
        EXPECT_NE(what.find("'" + text + "'"), std::string::npos) << what;
        EXPECT_NE(what.find(reasonPart), std::string::npos) << what;
    }
}

}  // namespace

// ---------------------------------------------------------------- Eq. 5 model

TEST(LinearModel, PaperDefaultsAndOpenLoopPoles) {
    const LinearTableModel m;
    EXPECT_DOUBLE_EQ(m.A()(2, 0), -1.5213e6);
    EXPECT_DOUBLE_EQ(m.A()(2, 1), -5.0257e4);
    EXPECT_DOUBLE_EQ(m.A()(2, 2), -815.2483);
    EXPECT_DOUBLE_EQ(m.B()[2], 1.5213e6);
    // docs/MODEL.md section 3: poles -751.0 and -32.11 +/- 31.54j rad/s.
    const auto p = eigenvaluesBalanced(m.A());
    for (const Complex& expected : {Complex(-751.0, 0), Complex(-32.11, 31.54), Complex(-32.11, -31.54)}) {
        double best = 1e300;
        for (const Complex& z : p) best = std::min(best, std::abs(z - expected));
        EXPECT_LT(best, 0.05) << expected;
    }
}

TEST(LinearModel, ZohMatchesFineRk4OverOneSample) {
    const LinearTableModel m;
    for (double Ts : {1e-3, 1.0 / 4096, 1.0 / 1024}) {
        const DiscreteModel d = m.discretizeZoh(Ts);
        const Eigen::Vector3d x0(1e-3, 2e-2, -3.0);
        for (double u : {0.0, 1e-3, -2e-3}) {
            const Eigen::Vector3d ref = rk4(m.A(), m.B(), x0, u, Ts, 2000);
            const Eigen::Vector3d zoh = d.Phi * x0 + d.Gamma * u;
            EXPECT_LT(relError(ref, zoh), 1e-12) << "Ts " << Ts << " u " << u;
        }
        // Gamma alone: the response to a unit held input from rest.
        EXPECT_LT(relError(rk4(m.A(), m.B(), Eigen::Vector3d::Zero(), 1.0, Ts, 2000), d.Gamma), 1e-12);
    }
}

TEST(LinearModel, ConfigReadsModelKeysAndDefaultsPlatenMassToTable) {
    Config cfg = defaultConfig();
    PlantParams plant = PlantParams::fromConfig(cfg);
    EXPECT_DOUBLE_EQ(LinearModelParams::fromConfig(cfg, plant.table).platenMass, 578.57);
    cfg.set("table.platen_mass", "600");
    plant = PlantParams::fromConfig(cfg);
    EXPECT_DOUBLE_EQ(LinearModelParams::fromConfig(cfg, plant.table).platenMass, 600.0);
    cfg.set("model.platen_mass", "550");
    cfg.set("model.a33", "-800");
    const LinearModelParams p = LinearModelParams::fromConfig(cfg, plant.table);
    EXPECT_DOUBLE_EQ(p.platenMass, 550.0);
    EXPECT_DOUBLE_EQ(p.a33, -800.0);
    cfg.set("model.a31", "1e6");
    EXPECT_THROW(LinearModelParams::fromConfig(cfg, plant.table), ConfigError);
    EXPECT_THROW(cfg.set("model.b3", "-1"), ConfigError);
}

// ---------------------------------------------------------------- Eqs. 9-10

TEST(PoleList, ParsesComplexForms) {
    auto p = parsePoleList("outer.poles", " -111.07+111.07j , -111.07-111.07j,-376.99 ", 3);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[0], Complex(-111.07, 111.07));
    EXPECT_EQ(p[1], Complex(-111.07, -111.07));
    EXPECT_EQ(p[2], Complex(-376.99, 0));
    p = parsePoleList("outer.poles", "-1e2+2.5e1i,-1e2-2.5e1i,-3e+2", 3);
    EXPECT_EQ(p[0], Complex(-100, 25));
    EXPECT_EQ(p[2], Complex(-300, 0));
    p = parsePoleList("outer.poles", "-2+j,-2-j,-5", 3);
    EXPECT_EQ(p[0], Complex(-2, 1));
    EXPECT_EQ(p[1], Complex(-2, -1));
    p = parsePoleList("outer.poles", "-5,-6,-7", 3);
    EXPECT_EQ(p[1], Complex(-6, 0));
}

TEST(PoleList, RejectsEveryBadInputNamingKeyAndValue) {
    expectConfigError("abc,-1,-2", "cannot parse");
    expectConfigError("-1+2k,-1-2k,-3", "cannot parse");
    expectConfigError("-1,,-3", "cannot parse");
    expectConfigError("-1,-2,-3,", "empty element");
    expectConfigError("", "expected 3 poles");
    expectConfigError("-1,-2", "expected 3 poles");
    expectConfigError("-1,-2,-3,-4", "expected 3 poles");
    expectConfigError("-1+2j,-1-3j,-4", "conjugate pairs");
    expectConfigError("-1+2j,-2,-3", "conjugate pairs");
    expectConfigError("-1+2j,-1+2j,-3", "conjugate pairs");
    expectConfigError("0,-1,-2", "not stable");
    expectConfigError("-1,-2,5", "not stable");
    expectConfigError("1+2j,1-2j,-3", "not stable");
    expectConfigError("2j,-2j,-3", "not stable");
    expectConfigError("nan,-1,-2", "cannot parse");
    expectConfigError("-inf,-1,-2", "cannot parse");
    expectConfigError("-1e999,-1,-2", "cannot parse");
}

TEST(PoleList, ControllerFactoryReportsBadPolesAsConfigError) {
    Config cfg = defaultConfig();
    cfg.set("outer.poles", "-1,-2");
    const ControllerContext ctx = contextFor(cfg);
    for (const char* name : {"outer", "drc", "dob"}) {
        try {
            ControllerRegistry::instance().create(name, ctx);
            ADD_FAILURE() << name;
        } catch (const ConfigError& e) {
            EXPECT_EQ(e.key(), "outer.poles");
        }
    }
}

TEST(Ackermann, ClosedLoopEigenvaluesAreExpOfRequestedPoles) {
    const LinearTableModel m;
    const char* sets[] = {kPaperLikePoles, "-222.144+222.144j,-222.144-222.144j,-942.478", "-100,-200,-300",
                          "-60+20j,-60-20j,-2000"};
    for (double Ts : {1e-3, 1.0 / 4096}) {
        const DiscreteModel d = m.discretizeZoh(Ts);
        for (const char* text : sets) {
            const auto s = parsePoleList("outer.poles", text, 3);
            const OuterLoopDesign des = designOuterLoop(d, s);
            // Independent eigenvalues: Eigen's solver on the similar matrix
            // S (Phi - Gamma K_f) S^-1, S = diag(1, Ts, Ts^2) (same eigenvalues).
            const Eigen::Vector3d S(1, Ts, Ts * Ts);
            const Eigen::Matrix3d Acl =
                S.asDiagonal() * (d.Phi - d.Gamma * des.Kf) * S.cwiseInverse().asDiagonal();
            const Eigen::Vector3cd eig = Eigen::EigenSolver<Eigen::Matrix3d>(Acl).eigenvalues();
            for (const Complex& p : s) {
                const Complex z = std::exp(p * Ts);
                double best = 1e300;
                for (int i = 0; i < 3; ++i) best = std::min(best, std::abs(eig[i] - z));
                EXPECT_LT(best / std::abs(z), 1e-9) << text << " Ts " << Ts << " pole " << p;
            }
        }
    }
}

TEST(Ackermann, MatchesTextbookFormulaInLongDouble) {
    using M3 = Eigen::Matrix<long double, 3, 3>;
    using V3 = Eigen::Matrix<long double, 3, 1>;
    const DiscreteModel d = LinearTableModel().discretizeZoh(1e-3);
    const auto s = parsePoleList("outer.poles", kPaperLikePoles, 3);
    const OuterLoopDesign des = designOuterLoop(d, s);
    const M3 Phi = d.Phi.cast<long double>();
    const V3 G = d.Gamma.cast<long double>();
    M3 W;
    W << G, Phi * G, Phi * Phi * G;
    const Eigen::VectorXd q = polynomialFromRoots(des.zPoles);
    const M3 qPhi = (long double)q[0] * M3::Identity() + (long double)q[1] * Phi +
                    (long double)q[2] * Phi * Phi + Phi * Phi * Phi;
    const Eigen::Matrix<long double, 1, 3> K = V3(0, 0, 1).transpose() * W.inverse() * qPhi;  // Eq. 9
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(double(K[i]) / des.Kf[i], 1.0, 1e-10) << i;
}

TEST(Ackermann, K0GivesUnitDcGainOfTheSimulatedClosedLoop) {
    const DiscreteModel d = LinearTableModel().discretizeZoh(1e-3);
    for (const char* text : {kPaperLikePoles, "-100,-200,-300"}) {
        const OuterLoopDesign des = designOuterLoop(d, parsePoleList("outer.poles", text, 3));
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        for (int k = 0; k < 5000; ++k) x = d.Phi * x + d.Gamma * (des.K0 * 1.0 - des.Kf.dot(x));  // Eq. 11
        EXPECT_NEAR(x[0], 1.0, 1e-9) << text;
        EXPECT_NEAR(x[1], 0.0, 1e-9) << text;
    }
}

TEST(Ackermann, PolynomialFromRootsExpandsConjugatePairs) {
    const Eigen::VectorXd c = polynomialFromRoots({Complex(-1, 2), Complex(-1, -2), Complex(-3, 0)});
    // (z^2 + 2z + 5)(z + 3) = z^3 + 5 z^2 + 11 z + 15
    ASSERT_EQ(c.size(), 4);
    EXPECT_DOUBLE_EQ(c[0], 15);
    EXPECT_DOUBLE_EQ(c[1], 11);
    EXPECT_DOUBLE_EQ(c[2], 5);
    EXPECT_DOUBLE_EQ(c[3], 1);
}

// ---------------------------------------------------------------- Kalman

namespace {

/// DARE residual written out independently of KalmanFilter.cpp, scaled by
/// sqrt(P_ii P_jj).
double independentRiccatiResidual(const DiscreteModel& d, const KalmanDesign& k) {
    const Eigen::MatrixXd& C = k.C;
    const Eigen::Matrix3d P = k.P;
    const Eigen::MatrixXd S = C * P * C.transpose() + k.R;
    const Eigen::Matrix3d rhs = d.Phi * P * d.Phi.transpose() -
                                d.Phi * P * C.transpose() * S.inverse() * C * P * d.Phi.transpose() + k.Q;
    double e = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            e = std::max(e, std::abs(rhs(i, j) - P(i, j)) / std::sqrt(P(i, i) * P(j, j)));
    return e;
}

KalmanDesign kalmanDesign(const DiscreteModel& d, bool withAcceleration, double q = 1e-4) {
    const int p = withAcceleration ? 2 : 1;
    Eigen::MatrixXd C(p, 3), R = Eigen::MatrixXd::Zero(p, p);
    C.row(0) = LinearTableModel::Cx();
    R(0, 0) = 1e-10;
    if (withAcceleration) {
        C.row(1) = LinearTableModel::Ca();
        R(1, 1) = 1e-4;
    }
    return designSteadyStateKalman(d, C, R, q * q);
}

}  // namespace

TEST(Kalman, SteadyStateGainSolvesTheRiccatiEquation) {
    const DiscreteModel d = LinearTableModel().discretizeZoh(1e-3);
    for (bool acc : {true, false}) {
        for (double q : {1e-5, 1e-4, 1e-3}) {
            const KalmanDesign k = kalmanDesign(d, acc, q);
            EXPECT_LT(independentRiccatiResidual(d, k), 1e-9) << "acc " << acc << " q " << q;
            EXPECT_LT(riccatiResidual(d, k), 1e-11);
            // M = P C^T (C P C^T + R)^-1
            const Eigen::MatrixXd M = k.P * k.C.transpose() * (k.C * k.P * k.C.transpose() + k.R).inverse();
            EXPECT_LT((M - k.M).norm() / M.norm(), 1e-9);
            // P is symmetric positive definite.
            EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(k.P).eigenvalues().minCoeff(), 0.0);
            // The estimation error (I - M C) Phi is stable.
            for (const Complex& z : eigenvaluesBalanced(d.Phi - k.M * k.C * d.Phi))
                EXPECT_LT(std::abs(z), 1.0);
        }
    }
}

TEST(Kalman, EstimateConvergesOnNoiseFreeLinearPlant) {
    const DiscreteModel d = LinearTableModel().discretizeZoh(1e-3);
    for (bool acc : {true, false}) {
        SteadyStateKalmanFilter kf(d, kalmanDesign(d, acc));
        Eigen::Vector3d x(2e-3, -0.05, 3.0);  // the plant does not start where the filter does
        Eigen::VectorXd y(acc ? 2 : 1);
        double err = 0;
        for (int k = 0; k < 3000; ++k) {
            const double u = 3e-3 * std::sin(2 * kPi * (0.5 + 1.0 * k * 1e-3) * k * 1e-3);
            y[0] = x[0];
            if (acc) y[1] = x[2];
            const Eigen::Vector3d xhat = kf.correct(y);  // x_hat[k|k]
            err = relError(x, xhat);
            kf.predict(u);
            x = d.Phi * x + d.Gamma * u;
        }
        EXPECT_LT(err, 1e-8) << "acc " << acc;
    }
}

TEST(Kalman, ProcessNoiseMustBePositiveAndMeasurementNoiseDefaultsToSensors) {
    Config cfg = defaultConfig();
    const OuterLoopSettings s = OuterLoopSettings::fromContext(contextFor(cfg));
    EXPECT_DOUBLE_EQ(s.displacementNoiseRms, 1e-5);
    EXPECT_DOUBLE_EQ(s.accelerationNoiseRms, 0.01);
    EXPECT_DOUBLE_EQ(s.processNoiseRms, 2e-5);  // the chosen default
    EXPECT_TRUE(s.useAcceleration);
    cfg.set("sensors.displacement_rms", "2e-5");
    EXPECT_DOUBLE_EQ(OuterLoopSettings::fromContext(contextFor(cfg)).displacementNoiseRms, 2e-5);
    cfg.set("kalman.displacement_rms", "3e-5");
    EXPECT_DOUBLE_EQ(OuterLoopSettings::fromContext(contextFor(cfg)).displacementNoiseRms, 3e-5);
    cfg.set("sensors.acceleration_rms", "0");
    try {
        OuterLoopSettings::fromContext(contextFor(cfg));
        ADD_FAILURE();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "kalman.acceleration_rms");
    }
    cfg.set("kalman.use_acceleration", "off");  // then the accelerometer is not used at all
    EXPECT_NO_THROW(OuterLoopSettings::fromContext(contextFor(cfg)));
    EXPECT_THROW(cfg.set("kalman.process_noise_rms", "0"), ConfigError);
}

// ---------------------------------------------------------------- timing contract

TEST(OuterController, CorrectsWithYkThenPredictsWithTheAppliedCommand) {
    const Config cfg = defaultConfig();
    OuterController c(contextFor(cfg));
    const OuterLoop& loop = c.loop();
    const KalmanDesign& k = loop.kalmanDesign();
    const DiscreteModel& d = loop.discreteModel();
    Measurement y;  // zeros
    y.x_table = 1e-4;
    y.a_table = 0.5;
    // Sample 0: x_hat[0|-1] = 0, corrected with y[0].
    Eigen::Vector2d yv(y.x_table, y.a_table);
    const Eigen::Vector3d x00 = k.M * yv;
    const double u0 = c.update(2e-3, y);
    EXPECT_NEAR(u0, loop.design().K0 * 2e-3 - loop.design().Kf.dot(x00), 1e-15);
    // Sample 1: the prediction used u0 (the applied command).
    const Eigen::Vector3d x10 = d.Phi * x00 + d.Gamma * u0;
    const Eigen::Vector3d x11 = x10 + k.M * (yv - k.C * x10);
    const double u1 = c.update(2e-3, y);
    EXPECT_NEAR(u1, loop.design().K0 * 2e-3 - loop.design().Kf.dot(x11), 1e-14);
    const auto sig = c.signals();
    ASSERT_EQ(sig.size(), 4u);
    EXPECT_EQ(sig[0].first, "u_r");
    EXPECT_DOUBLE_EQ(sig[0].second, u1);
    EXPECT_EQ(sig[1].first, "xhat_x");
    EXPECT_DOUBLE_EQ(sig[1].second, x11[0]);
    EXPECT_EQ(sig[3].first, "xhat_a");
    EXPECT_DOUBLE_EQ(sig[3].second, x11[2]);
}

TEST(DrcController, AppliesUrMinusDeAndFeedsUrToTheKalmanModel) {
    const Config cfg = defaultConfig();
    DrcController c(contextFor(cfg));
    OuterController ref(contextFor(cfg));  // the same outer loop without compensator
    Measurement y;
    y.F_actuator = 5000.0;  // N
    y.a_table = 2.0;        // m/s^2
    y.x_table = 1e-4;
    DisturbanceCompensator comp(815.2483, 578.57, 1.5213e6, 0.002, 1e-3);
    for (int k = 0; k < 5; ++k) {
        const double FL = y.F_actuator - 578.57 * y.a_table;  // Eq. 7
        const double de = comp.step(FL);
        const double ur = ref.update(1e-3, y);
        const double u = c.update(1e-3, y);
        EXPECT_NEAR(u, ur - de, 1e-15) << k;  // Eq. 8, with the estimate driven by u_r
        const auto sig = c.signals();
        EXPECT_EQ(sig[0].first, "u_r");
        EXPECT_NEAR(sig[0].second, ur, 1e-15);
        EXPECT_EQ(sig[1].first, "d_e");
        EXPECT_NEAR(sig[1].second, de, 1e-18);
        EXPECT_EQ(sig[2].first, "F_L");
        EXPECT_DOUBLE_EQ(sig[2].second, FL);
        y.F_actuator += 100.0;
    }
}

// ---------------------------------------------------------------- Eq. 6 filter

TEST(DrcFilter, DiscreteResponseMatchesContinuousBelow50Hz) {
    const double Ts = 1e-3;
    for (double T : {0.001, 0.002, 0.006}) {
        DisturbanceCompensator c(815.2483, 578.57, 1.5213e6, T, Ts);
        // DC gain is exact: -a0 / (m_t b3).
        EXPECT_NEAR(c.filter().frequencyResponse(0, Ts).real() / (-815.2483 / (578.57 * 1.5213e6)), 1.0,
                    1e-12);
        for (double f = 0.1; f <= 50.0; f *= 1.1) {
            const double w = 2 * kPi * f;
            const auto Hd = c.filter().frequencyResponse(w, Ts), Hc = c.continuousResponse(w);
            // Tustin's warping w_c = (2/Ts) tan(w Ts/2): below 50 Hz at 1 kHz
            // this keeps |H| within 1 % and the phase within 0.1 deg.
            EXPECT_NEAR(std::abs(Hd) / std::abs(Hc), 1.0, 0.01) << "T " << T << " f " << f;
            EXPECT_NEAR(std::arg(Hd / Hc) * 180 / kPi, 0.0, 0.1) << "T " << T << " f " << f;
        }
        // Proper and causal: first order with a feedthrough term.
        EXPECT_EQ(c.filter().numerator().size(), 2u);
        EXPECT_EQ(c.filter().denominator().size(), 2u);
        EXPECT_LT(std::abs(c.filter().denominator()[1]), 1.0);  // the pole -1/T maps inside |z| = 1
    }
}

TEST(DrcFilter, MaxFrequencyForFilterIsOneOverTenPiT) {
    EXPECT_NEAR(DisturbanceCompensator::maxFrequencyForFilter(0.0064), 4.97,
                0.01);  // docs/MODEL.md: 5 Hz -> 6.4 ms
    EXPECT_NEAR(DisturbanceCompensator::maxFrequencyForFilter(0.002), 1 / (10 * kPi * 0.002), 1e-12);
}

TEST(DrcFilter, StepResponseOfDiscreteFilterMatchesDirectForm) {
    // y[k] = b0 x[k] + b1 x[k-1] - a1 y[k-1] for a unit step, independent recursion.
    DiscreteTransferFunction h({2.0, -1.0}, {1.0, -0.5});
    double yPrev = 0, xPrev = 0;
    for (int k = 0; k < 20; ++k) {
        const double x = 1.0, y = 2.0 * x - 1.0 * xPrev + 0.5 * yPrev;
        EXPECT_NEAR(h.step(x), y, 1e-15);
        yPrev = y;
        xPrev = x;
    }
}

// ---------------------------------------------------------------- DOB

namespace {

/// C (zI - Phi)^-1 Gamma at z = exp(j w Ts): the ZOH model's response.
Complex zohResponse(const DiscreteModel& d, double omega) {
    const Complex z = std::exp(Complex(0, omega * d.Ts));
    const Eigen::Matrix3cd M = z * Eigen::Matrix3cd::Identity() - d.Phi.cast<Complex>();
    return (LinearTableModel::Cx().cast<Complex>() * M.inverse() * d.Gamma.cast<Complex>())(0, 0);
}

}  // namespace

TEST(Dob, FiltersMatchContinuousQAndQPnInverseBelow50Hz) {
    const double Ts = 1e-3;
    const LinearTableModel nominal;
    const DisturbanceObserver dob(nominal, 30.0, Ts);
    for (double f = 0.1; f <= 50.0; f *= 1.1) {
        const double w = 2 * kPi * f;
        // y path: Tustin of Q P_n^-1 against the continuous filter.
        const Complex Fy = dob.yFilter().frequencyResponse(w, Ts);
        EXPECT_NEAR(std::abs(Fy / dob.qInverseResponse(w)), 1.0, 0.01) << f;
        EXPECT_NEAR(std::arg(Fy / dob.qInverseResponse(w)) * 180 / kPi, 0.0, 1.0) << f;
        // u path F_y P_n,zoh: Q with the hold's half-sample delay e^{-j w Ts/2}.
        const Complex Fu = Fy * zohResponse(dob.nominalModel(), w);
        const Complex expected = dob.qResponse(w) * std::exp(Complex(0, -w * Ts / 2));
        EXPECT_NEAR(std::abs(Fu / expected), 1.0, 0.01) << f;
        EXPECT_NEAR(std::arg(Fu / expected) * 180 / kPi, 0.0, 1.0) << f;
    }
    // Q P_n^-1 = Q / P_n with P_n = b3 / D(s) written out from Eq. 5.
    const Complex s(0, 2 * kPi * 5);
    const Complex Pn = 1.5213e6 / (s * s * s + 815.2483 * s * s + 5.0257e4 * s + 1.5213e6);
    EXPECT_NEAR(std::abs(dob.qInverseResponse(s.imag()) * Pn / dob.qResponse(s.imag()) - 1.0), 0.0, 1e-12);
}

TEST(Dob, NominalPlantGivesNoEstimateAndAnInputDisturbanceIsRecovered) {
    const double Ts = 1e-3;
    const LinearTableModel nominal;
    const DiscreteModel d = nominal.discretizeZoh(Ts);  // the plant: Eq. 5 exactly, held input
    for (double dist : {0.0, 1e-3}) {
        DisturbanceObserver dob(nominal, 30.0, Ts);
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        double maxDhat = 0;
        for (int k = 0; k < 2000; ++k) {
            const double uc = 2e-3 * std::sin(2 * kPi * 3.0 * k * Ts);
            const double u = dob.step(uc, x[0]);
            EXPECT_NEAR(u, uc - dob.disturbance(), 1e-18);
            maxDhat = std::max(maxDhat, std::abs(dob.disturbance()));
            x = d.Phi * x + d.Gamma * (u + dist);  // the plant sees u + d (input disturbance)
        }
        if (dist == 0)
            EXPECT_LT(maxDhat, 1e-15);  // Q (P_n^-1 P - 1) = 0 with the nominal plant
        else
            EXPECT_NEAR(dob.disturbance(), dist, 1e-9 * dist);  // d_hat -> d since Q(0) = 1
    }
}

// ---------------------------------------------------------------- registry

TEST(Registry, ControllersAreRegisteredWithTheirParameters) {
    const auto& reg = ControllerRegistry::instance();
    for (const char* name : {"none", "outer", "drc", "dob"}) {
        ASSERT_NE(reg.find(name), nullptr) << name;
        EXPECT_FALSE(reg.find(name)->description.empty());
    }
    const Config cfg = defaultConfig();
    for (const char* key :
         {"model.a31", "model.a32", "model.a33", "model.b3", "model.platen_mass", "outer.poles",
          "kalman.use_acceleration", "kalman.process_noise_rms", "kalman.displacement_rms",
          "kalman.acceleration_rms", "drc.filter_time_constant", "dob.cutoff_hz"})
        EXPECT_TRUE(cfg.has(key)) << key;
    EXPECT_LT(cfg.getReal("drc.filter_time_constant"), 1 / (5 * 2 * kPi * 5.0));  // T < 1/(5 w_r), 5 Hz
    const std::string ini = cfg.toIni();
    EXPECT_NE(ini.find("[outer]"), std::string::npos);
    EXPECT_NE(ini.find("filter_time_constant"), std::string::npos);
}

TEST(Registry, DesignReportHasTheDesignNumbers) {
    const Config cfg = defaultConfig();
    const ControllerContext ctx = contextFor(cfg);
    const std::string drc = designReport("drc", ctx).str();
    for (const char* key : {"\"Kf\"", "\"K0\"", "\"gain_M\"", "\"poles_z_achieved\"", "\"estimator_poles_z\"",
                            "\"numerator_zinv\"", "\"max_reference_frequency_hz\""})
        EXPECT_NE(drc.find(key), std::string::npos) << key;
    EXPECT_NE(designReport("dob", ctx).str().find("\"y_filter\""), std::string::npos);
    EXPECT_NE(designReport("none", ctx).str().find("no model-based design"), std::string::npos);
    EXPECT_THROW(designReport("nonsense", ctx), ConfigError);
}

// K_f from matching the characteristic polynomial directly (no Ackermann):
// the coefficients of det(zI - (Phi - Gamma K)) are affine in K, so
// c(K) = c(0) + J K with J's columns c(e_i) - c(0); solve J K = q - c(0).
// 3x3 coefficients from traces: z^3 + a2 z^2 + a1 z + a0 with a2 = -tr A,
// a1 = (tr(A)^2 - tr(A^2))/2, a0 = -det A. Two sample rates, two pole sets;
// K_0 checked by simulating the closed loop to steady state.
TEST(Ackermann, MatchesCharacteristicPolynomialMatchingAtTwoRates) {
    auto coeffs = [](const Eigen::Matrix3d& A) {
        const double t = A.trace(), t2 = (A * A).trace();
        return Eigen::Vector3d(-A.determinant(), 0.5 * (t * t - t2), -t);  // a0, a1, a2
    };
    for (double Ts : {1e-3, 1.0 / 2048})
        for (const char* text : {"-222.144+222.144j,-222.144-222.144j,-942.478", "-150,-300+80j,-300-80j"}) {
            const DiscreteModel d = LinearTableModel().discretizeZoh(Ts);
            const auto s = parsePoleList("outer.poles", text, 3);
            const OuterLoopDesign des = designOuterLoop(d, s);
            // desired polynomial from the z-poles, expanded here
            std::complex<double> p[4] = {1, 0, 0, 0};  // z^3 + p1 z^2 + p2 z + p3
            int deg = 0;
            for (const Complex& sp : s) {
                const Complex z = std::exp(sp * Ts);
                for (int i = deg + 1; i >= 1; --i) p[i] -= z * p[i - 1];
                ++deg;
            }
            const Eigen::Vector3d q(p[3].real(), p[2].real(), p[1].real());
            const Eigen::Vector3d c0 = coeffs(d.Phi);
            Eigen::Matrix3d J;
            for (int i = 0; i < 3; ++i) {
                Eigen::RowVector3d e = Eigen::RowVector3d::Zero();
                e[i] = 1;
                J.col(i) = coeffs(d.Phi - d.Gamma * e) - c0;
            }
            const Eigen::Vector3d K = J.fullPivLu().solve(q - c0);
            for (int i = 0; i < 3; ++i)
                EXPECT_NEAR(K[i] / des.Kf[i], 1.0, 1e-6) << text << " Ts " << Ts << " i " << i;
            Eigen::Vector3d x = Eigen::Vector3d::Zero();
            for (int k = 0; k < 20000; ++k) x = d.Phi * x + d.Gamma * (des.K0 - des.Kf.dot(x));
            EXPECT_NEAR(x[0], 1.0, 1e-9) << text << " Ts " << Ts;
        }
}

// The per-sample signal path (signalNames once, signalValues per sample)
// records what signals() reports, for every built-in controller.
TEST(Controllers, SignalValuesMatchSignalsOfEachBuiltin) {
    const Config cfg = defaultConfig();
    for (const char* name : {"none", "outer", "drc", "dob"}) {
        auto c = ControllerRegistry::instance().create(name, contextFor(cfg));
        const auto names = c->signalNames();
        Measurement y;
        y.a_masses = {0.0, 0.0};
        for (int k = 0; k < 5; ++k) {
            y.x_table = 1e-4 * k;
            y.a_table = 0.5 * k;
            y.F_actuator = 100.0 * k;
            c->update(1e-3, y);
            const auto sig = c->signals();
            ASSERT_EQ(sig.size(), names.size()) << name;
            std::vector<double> values(names.size(), NAN);
            c->signalValues(values.data(), values.size());
            for (size_t i = 0; i < sig.size(); ++i) {
                EXPECT_EQ(names[i], sig[i].first) << name;
                EXPECT_EQ(values[i], sig[i].second) << name << " " << sig[i].first;
            }
        }
    }
}

// What a plug-in registers is checked before anything is declared
// (tests/fuzz/fuzz_plugin.cpp): each refusal a ConfigError of one printable
// line naming the controller; every built-in passes the same checks.
TEST(Registry, RegistrationsAreValidatedBeforeAnythingIsDeclared) {
    for (const auto& info : ControllerRegistry::instance().all())
        EXPECT_NO_THROW(validateControllerInfo(info));
    const auto good = [] {
        ControllerInfo info;
        info.name = "fuzzcheck";
        info.description = "a test registration";
        info.factory = [](const ControllerContext&) { return std::unique_ptr<Controller>(); };
        ParamSpec p;
        p.key = "fuzzcheck.gain";
        p.defaultValue = "0.5";
        p.unit = "-";
        p.help = "gain";
        p.check = ParamCheck::Positive;
        info.parameters.push_back(p);
        info.tunables.push_back(keyTunable("fuzzcheck.gain", "-", "gain", TuneScale::Log, 0.1, 2));
        return info;
    };
    EXPECT_NO_THROW(validateControllerInfo(good()));
    const std::vector<std::pair<std::string, std::function<void(ControllerInfo&)>>> bad{
        {"name", [](ControllerInfo& i) { i.name = "two words"; }},
        {"name", [](ControllerInfo& i) { i.name = std::string(100, 'a'); }},
        {"name", [](ControllerInfo& i) { i.name = "x\x1b[31m"; }},
        {"standard", [](ControllerInfo& i) { i.name = "standard"; }},
        {"description", [](ControllerInfo& i) { i.description = "line 1\nline 2"; }},
        {"factory", [](ControllerInfo& i) { i.factory = nullptr; }},
        {"parameter key", [](ControllerInfo& i) { i.parameters[0].key = "fuzzcheck..gain"; }},
        {"parameter key", [](ControllerInfo& i) { i.parameters[0].key = "fuzzcheck.gain = 1 #"; }},
        {"help", [](ControllerInfo& i) { i.parameters[0].help = "gain\n[table]\nkp = 9"; }},
        {"declared twice", [](ControllerInfo& i) { i.parameters.push_back(i.parameters[0]); }},
        {"another type",
         [](ControllerInfo& i) { i.parameters[0].key = "table.kp", i.parameters[0].type = ParamType::Text; }},
        {"default", [](ControllerInfo& i) { i.parameters[0].defaultValue = "-1"; }},
        {"default", [](ControllerInfo& i) { i.parameters[0].defaultValue = "fast"; }},
        {"white space", [](ControllerInfo& i) { i.parameters[0].defaultValue = " 0.5"; }},
        {"without choices", [](ControllerInfo& i) { i.parameters[0].type = ParamType::Choice; }},
        {"choice",
         [](ControllerInfo& i) {
             i.parameters[0].type = ParamType::Choice;
             i.parameters[0].choices = {"0.5", "0.5"};
         }},
        {"no declared key", [](ControllerInfo& i) { i.tunables[0].name = "nosuch.key"; }},
        {"lower < upper", [](ControllerInfo& i) { i.tunables[0].upper = 0.05; }},
        {"lower < upper", [](ControllerInfo& i) { i.tunables[0].upper = NAN; }},
        {"lower > 0", [](ControllerInfo& i) { i.tunables[0].lower = 0; }},
        {"maxRateFraction", [](ControllerInfo& i) { i.tunables[0].maxRateFraction = -1; }},
        {"get or set", [](ControllerInfo& i) { i.tunables[0].set = nullptr; }},
        {"listed twice", [](ControllerInfo& i) { i.tunables.push_back(i.tunables[0]); }},
    };
    for (const auto& [names, change] : bad) {
        ControllerInfo info = good();
        change(info);
        try {
            validateControllerInfo(info);
            ADD_FAILURE() << "accepted, expected a refusal naming " << names;
        } catch (const ConfigError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(names), std::string::npos) << m;
            EXPECT_EQ(m.rfind("controller '", 0), 0u) << m;
            EXPECT_EQ(oneLine(m), m);
            EXPECT_LE(m.size(), 300u) << m;
        }
    }
    // add() refuses the same, before declaring any of its parameters.
    ControllerInfo info = good();
    info.parameters[0].key = "fuzzcheck.never_declared";
    info.parameters[0].defaultValue = "nope";
    EXPECT_THROW(ControllerRegistry::instance().add(info), ConfigError);
    EXPECT_EQ(findParameter("fuzzcheck.never_declared"), nullptr);
}
