// Physics of the plant, on both engines, against independent results:
// rest, constant command, the analytical linearization of Eq. 13, the
// chain's natural frequencies, and the valve clamp.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "TestSupport.h"
#include "apps/engines/SimbodyPlant.h"
#include "models/ReferenceModel.h"
#include "models/Specimen.h"

using namespace vrths;
using namespace vrths::test;

namespace {

const char* kEngines[] = {"simbody", "reference"};

PlantParams bareTable() {
    PlantParams p;
    p.specimen = SpecimenKind::Off;
    return p;
}

/// Independent linearization of Eq. 13 with the chain at p_L = 0, u = x1:
/// sqrt((p_s - sgn(e) p_L)/rho) -> sqrt(p_s/rho), so p_L' = -c(A_p x2 +
/// C_tl p_L) + c k_q (u - x1), c = 4 beta_e/V_t, k_q = C_d w k_sv k_p sqrt(p_s/rho).
/// State [x1 v1 pL (x_i v_i)...], input u; returns the augmented [[A B];[0 0]].
Eigen::MatrixXd linearizedAugmented(const PlantParams& p) {
    const TableParams& t = p.table;
    const int N = describeSpecimen(p).numCoordinates(), n = 3 + 2 * N;  // the chain's masses
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    const double c = 4 * t.bulkModulus / t.volume;
    const double kq = t.valveGain * t.kp * std::sqrt(t.supplyPressure / t.oilDensity);
    const double m1 = t.platenMass + (p.hasSpecimen() ? p.vehicle.wheelMass : 0.0);
    M(0, 1) = 1;
    M(1, 2) = t.pistonArea / m1;
    M(2, 0) = -c * kq;
    M(2, 1) = -c * t.pistonArea;
    M(2, 2) = -c * t.leakage;
    M(2, n) = c * kq;
    // Suspension i between body "lo" (platen for i = 0) and mass i.
    for (int i = 0; i < N; ++i) {
        const int lo_x = i == 0 ? 0 : 3 + 2 * (i - 1), lo_v = lo_x + 1;
        const int xi = 3 + 2 * i, vi = xi + 1;
        const double k = p.vehicle.stiffnesses[size_t(i)], d = p.vehicle.dampings[size_t(i)];
        const double mlo = i == 0 ? m1 : p.vehicle.masses[size_t(i - 1)];
        const double mi = p.vehicle.masses[size_t(i)];
        M(xi, vi) = 1;
        // force on mass i: k (x_lo - x_i) + d (v_lo - v_i); minus that on lo
        M(vi, lo_x) += k / mi;
        M(vi, xi) -= k / mi;
        M(vi, lo_v) += d / mi;
        M(vi, vi) -= d / mi;
        M(lo_v, lo_x) -= k / mlo;
        M(lo_v, xi) += k / mlo;
        M(lo_v, lo_v) -= d / mlo;
        M(lo_v, vi) += d / mlo;
    }
    return M;
}

}  // namespace

TEST(Plant, TableAtRestWithZeroCommandStaysAtRest) {
    for (const char* engine : kEngines)
        for (bool specimen : {false, true}) {
            PlantParams p;
            p.specimen = specimen ? SpecimenKind::Quarter : SpecimenKind::Off;
            const EngineRun r = runOpenLoop(
                p, engineNamed(engine), [](double) { return 0.0; }, 2000);
            ASSERT_EQ(r.stats.status, RunStatus::Ok) << r.stats.message;
            for (const char* col : {"x_table", "v_table", "a_table", "p_load"}) {
                const auto v = r.series.get(col);
                for (double x : v) ASSERT_EQ(x, 0.0) << engine << " " << col;
            }
        }
}

TEST(Plant, ConstantCommandSettlesToCommand) {
    const double u0 = 0.002;  // 2 mm
    for (const char* engine : kEngines) {
        // Bare table: poles -751, -32 +- 31.5j rad/s: settled to 1e-6 within 1 s.
        const EngineRun bare = runOpenLoop(
            bareTable(), engineNamed(engine), [=](double) { return u0; }, 1000);
        EXPECT_NEAR(bare.series.get("x_table").back(), u0, 1e-6 * u0) << engine;
        // With the vehicle (slowest mode 0.77 Hz, zeta 0.11): 25 s.
        PlantParams withVehicle;
        const TableParams& t = withVehicle.table;
        const EngineRun r = runOpenLoop(
            withVehicle, engineNamed(engine), [=](double) { return u0; }, 25000);
        EXPECT_NEAR(r.series.get("x_table").back(), u0, 1e-4 * u0) << engine;
        EXPECT_NEAR(r.series.get("x_carbody").back(), u0, 1e-3 * u0) << engine;
        // springs relaxed: residual actuator force below 0.1 N (k_b u0 = 1772 N)
        EXPECT_NEAR(t.pistonArea * r.series.get("p_load").back(), 0.0, 0.1) << engine;
    }
}

TEST(Plant, SmallSignalStepMatchesAnalyticalLinearization) {
    // A 10 um step: the square root's pressure dependence is a relative
    // effect of p_L/(2 p_s) ~ 1e-5, far below the 1e-3 asserted.
    const double u0 = 1e-5, Ts = 1e-3;
    const long last = 2000;
    for (bool specimen : {false, true}) {
        PlantParams p;
        p.specimen = specimen ? SpecimenKind::Quarter : SpecimenKind::Off;
        // exact ZOH, computed with p_L in MPa (similarity D M D^-1) so the
        // matrix exponential is well scaled (entries ~1e11 otherwise).
        const int n = 3 + 2 * describeSpecimen(p).numCoordinates() + 1;
        Eigen::MatrixXd D = Eigen::MatrixXd::Identity(n, n);
        D(2, 2) = 1e-6;
        const Eigen::MatrixXd Phi = D.inverse() * (D * linearizedAugmented(p) * D.inverse() * Ts).exp() * D;
        Eigen::VectorXd z = Eigen::VectorXd::Zero(Phi.rows());
        z[z.size() - 1] = u0;
        std::vector<double> xlin;
        for (long k = 0; k <= last; ++k) {
            xlin.push_back(z[0]);
            z = Phi * z;
        }
        double peak = 0;
        for (double x : xlin) peak = std::max(peak, std::abs(x));
        for (const char* engine : kEngines) {
            const EngineRun r = runOpenLoop(
                p, engineNamed(engine), [=](double) { return u0; }, last);
            const auto x = r.series.get("x_table");
            ASSERT_EQ(x.size(), xlin.size());
            double err = 0;
            for (size_t k = 0; k < x.size(); ++k) err = std::max(err, std::abs(x[k] - xlin[k]));
            EXPECT_LT(err, 1e-3 * peak) << engine << " specimen " << specimen;
        }
    }
}

TEST(Plant, PlatenLockedChainFrequenciesMatchEigenvaluesOfMK) {
    // Tab. 1 with the platen (and wheel set) held: M = diag(m_b, m_c),
    // K = [k_b + k_c, -k_c; -k_c, k_c].
    const PlantParams p;
    const auto& v = p.vehicle;
    Eigen::Matrix2d M, K;
    M << v.masses[0], 0, 0, v.masses[1];
    K << v.stiffnesses[0] + v.stiffnesses[1], -v.stiffnesses[1], -v.stiffnesses[1], v.stiffnesses[1];
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> analytic(K, M);
    const double twoPi = 2 * M_PI;
    const Eigen::Vector2d fAnalytic = analytic.eigenvalues().cwiseSqrt() / twoPi;
    EXPECT_NEAR(fAnalytic[0], 0.773, 5e-4);  // docs/MODEL.md / issue: 0.773 Hz
    EXPECT_NEAR(fAnalytic[1], 7.020, 5e-4);  //                     7.020 Hz

    // The Simbody plant's stiffness seen by the masses: acceleration per
    // unit displacement, platen held at 0, velocities 0.
    SimbodyPlant plant(p);
    SimTK::State s = plant.makeInitialState();
    Eigen::Matrix2d minusMinvK;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) plant.getSpecimen().bounce(i).setOneQ(s, 0, i == j ? 1e-3 : 0.0);
        plant.getSystem().realize(s, SimTK::Stage::Acceleration);
        for (int i = 0; i < 2; ++i) minusMinvK(i, j) = plant.getSpecimen().bounce(i).getOneUDot(s, 0) / 1e-3;
    }
    const Eigen::Vector2cd lam = minusMinvK.eigenvalues();
    std::vector<double> fSimbody{std::sqrt(-lam[0].real()) / twoPi, std::sqrt(-lam[1].real()) / twoPi};
    std::sort(fSimbody.begin(), fSimbody.end());
    EXPECT_NEAR(fSimbody[0], fAnalytic[0], 1e-9);
    EXPECT_NEAR(fSimbody[1], fAnalytic[1], 1e-9);

    // The same from the reference model's right-hand side.
    ReferenceModel ref(p);
    Eigen::Matrix2d refMinvK;
    Eigen::VectorXd x(ref.size()), dx(ref.size());
    for (int j = 0; j < 2; ++j) {
        x.setZero();
        x[j] = 1e-3;  // q = the chain's masses, then q', then the table
        const double u = 0.0;
        ref.derivative(x, &u, dx);
        for (int i = 0; i < 2; ++i) refMinvK(i, j) = dx[2 + i] / 1e-3;
    }
    EXPECT_NEAR((refMinvK - minusMinvK).norm(), 0.0, 1e-9 * minusMinvK.norm());
}

TEST(Plant, ChainOfOneMassAndZeroWheelMass) {
    // N = 1, m_w = 0: the classic sprung mass; frequency sqrt(k/m) with the platen held.
    PlantParams p;
    p.vehicle.wheelMass = 0;
    p.vehicle.masses = {1000};
    p.vehicle.stiffnesses = {4e5};
    p.vehicle.dampings = {2000};
    SimbodyPlant plant(p);
    SimTK::State s = plant.makeInitialState();
    plant.getSpecimen().bounce(0).setOneQ(s, 0, 1e-3);
    plant.getSystem().realize(s, SimTK::Stage::Acceleration);
    EXPECT_NEAR(plant.getSpecimen().bounce(0).getOneUDot(s, 0), -4e5 * 1e-3 / 1000, 1e-12);
    // And both engines agree on a step.
    const auto a = runOpenLoop(
        p, engineNamed("simbody"), [](double) { return 1e-3; }, 500);
    const auto b = runOpenLoop(
        p, engineNamed("reference"), [](double) { return 1e-3; }, 500);
    const auto xa = a.series.get("x_mass1"), xb = b.series.get("x_mass1");
    for (size_t k = 0; k < xa.size(); ++k) ASSERT_NEAR(xa[k], xb[k], 1e-5 * 1e-3);
}

TEST(Plant, ValveSquareRootIsClampedNeverNaN) {
    // p_L beyond p_s with (u - x1) > 0: the argument p_s - p_L < 0 is clamped
    // at zero, the valve passes no flow, p_L' = -c (A_p x2 + C_tl p_L).
    PlantParams p;
    const TableParams& t = p.table;
    const double pL = 1.5 * t.supplyPressure, u = 1e-3;
    const double expected = -(4 * t.bulkModulus / t.volume) * (t.leakage * pL);

    ReferenceModel ref(p);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(ref.size()), dx(ref.size());
    const int pressure = ref.tableIndex(0) + 2;
    x[pressure] = pL;
    EXPECT_EQ(ref.derivative(x, &u, dx), 1);
    EXPECT_TRUE(dx.allFinite());
    EXPECT_NEAR(dx[pressure], expected, 1e-9 * std::abs(expected));
    const double minusU = -u;
    EXPECT_EQ(ref.derivative(x, &minusU, dx), 0);  // e < 0: argument p_s + p_L > 0

    SimbodyPlant plant(p);
    SimTK::State s = plant.makeInitialState();
    plant.getActuator().setLoadPressure(s, pL);
    plant.getActuator().setCommand(s, u);
    const long before = plant.getActuator().clampedEvaluations();
    plant.getSystem().realize(s, SimTK::Stage::Acceleration);
    EXPECT_TRUE(plant.getActuator().valveSaturated(s));
    EXPECT_EQ(plant.getActuator().clampedEvaluations(), before + 1);
    const double zdot = s.getZDot()[0];
    EXPECT_TRUE(std::isfinite(zdot));
    EXPECT_NEAR(zdot, expected, 1e-9 * std::abs(expected));
}
