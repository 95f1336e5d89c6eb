// The full train (train = constant): the consist's geometry, the summed
// modal load step, and the whole train of constant axle loads on one span
// against the superposition of Fryba's moving-force solution (docs/MODEL.md
// section 8), extended past each axle's exit by the free vibration of the
// undamped modes.
#include <gtest/gtest.h>

#include <filesystem>

#include "MovingLoad.h"
#include "TestSupport.h"
#include "bridge/ModalBridge.h"
#include "bridge/VbiParams.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Fryba's moving force in modal form, valid for all t >= 0: while the force
/// is on the undamped span (0 <= t <= L/v) mode j follows
///   q_j(t) = w0 [sin(j omega t) - (alpha / j) sin(omega_j t)] / (j^2 (j^2 - alpha^2)),
/// the terms of FrybaMovingForce::deflection; after the exit at T = L/v it
/// vibrates freely, q_j(t) = q_j(T) cos(omega_j (t - T)) + q̇_j(T) / omega_j
/// sin(omega_j (t - T)). Before the entry (t < 0) it is 0.
class FrybaWithFreeVibration {
public:
    FrybaWithFreeVibration(double L, double EI, double m, double P, double v, int terms)
        : m_L(L), m_v(v), m_terms(terms) {
        m_w1 = (kPi / L) * (kPi / L) * std::sqrt(EI / m);
        m_alpha = kPi * v / (m_w1 * L);
        m_w0 = 2 * P * L * L * L / (std::pow(kPi, 4) * EI);
    }
    double deflection(double x, double t) const {
        if (t < 0) return 0;
        const double T = m_L / m_v, omega = kPi * m_v / m_L;
        double w = 0;
        for (int j = 1; j <= m_terms; ++j) {
            const double jj = double(j) * j, wj = jj * m_w1, c = m_w0 / (jj * (jj - m_alpha * m_alpha));
            auto q = [&](double s) { return c * (std::sin(j * omega * s) - m_alpha / j * std::sin(wj * s)); };
            auto qd = [&](double s) {
                return c * (j * omega * std::cos(j * omega * s) - m_alpha / j * wj * std::cos(wj * s));
            };
            const double qj =
                t <= T ? q(t) : q(T) * std::cos(wj * (t - T)) + qd(T) / wj * std::sin(wj * (t - T));
            w += qj * std::sin(j * kPi * x / m_L);
        }
        return w;
    }

private:
    double m_L, m_v, m_w1, m_alpha, m_w0;
    int m_terms;
};

}  // namespace

TEST(Train, ConsistGeometryIsTheCrh380aLikeDefault) {
    // 8 cars of 25 m, bogies 17.5 m apart, wheelbase 2.5 m: per car the axles
    // 0, 2.5, 17.5, 20 m behind its first axle, cars 25 m apart.
    const auto d = trainAxleOffsets(8, 25, 17.5, 2.5);
    ASSERT_EQ(d.size(), 32u);
    for (int c = 0; c < 8; ++c) {
        EXPECT_NEAR(d[size_t(4 * c)], 25.0 * c, 1e-12);
        EXPECT_NEAR(d[size_t(4 * c + 1)], 25.0 * c + 2.5, 1e-12);
        EXPECT_NEAR(d[size_t(4 * c + 2)], 25.0 * c + 17.5, 1e-12);
        EXPECT_NEAR(d[size_t(4 * c + 3)], 25.0 * c + 20.0, 1e-12);
    }
}

TEST(Train, SummedModalLoadStepEqualsTheSingleForceStep) {
    BridgeParams p;
    ModalBridge a(p, 1e-3), b(p, 1e-3);
    Eigen::VectorXd P = Eigen::VectorXd::Zero(a.numModes());
    for (int k = 0; k < 500; ++k) {
        const double x = 0.4 * k, F = 5e4 + 10.0 * k;
        a.step(F, x);
        P.setZero();
        b.addModalLoad(0.25 * F, x, P);
        b.addModalLoad(0.75 * F, x, P);
        b.stepWithModalLoad(P);
    }
    EXPECT_LT((a.getState().q - b.getState().q).cwiseAbs().maxCoeff(),
              1e-12 * a.getState().q.cwiseAbs().maxCoeff());
}

TEST(Train, ModalFrybaHelperMatchesFrybaWhileTheForceIsOn) {  // the helper itself, against MovingLoad.h
    const double L = 66, EI = 1.1e12, m = 35000, P = 142245, v = 350 / 3.6;
    const FrybaMovingForce fryba(L, EI, m, P, v, 50);
    const FrybaWithFreeVibration helper(L, EI, m, P, v, 50);
    for (double t = 0; t <= L / v; t += 0.01)
        EXPECT_NEAR(helper.deflection(0.5 * L, t), fryba.deflection(0.5 * L, t), 1e-12);
}

// The 8-car train of constant axle loads (all 32 axles 142245 N: the
// physical axle as load = moving-force with the same force) over one
// undamped 66 m span at 350 km/h, on the standard model (monolithic RK4)
// and in the RTHS substructure (controller none: the bridge step with the
// summed generalized forces). The midspan deflection over the whole run
// against the superposed Fryba solution: within 1 % of its peak.
TEST(Train, AllAxlesAsConstantLoadsMatchSuperposedFryba) {
    const double L = 66, EI = 1.1e12, m = 35000, P = 142245, v = 350 / 3.6, approach = 10;
    const auto d = trainAxleOffsets(8, 25, 17.5, 2.5);
    const FrybaWithFreeVibration one(L, EI, m, P, v, 50);
    for (const char* controller : {"standard", "none"}) {
        const std::string dir = tempPath(std::string("train_fryba_") + controller);
        std::string err;
        ASSERT_EQ(
            runVrths(std::string("vbi --engine reference --controller ") + controller +
                         " --train constant --load moving-force --load.force 142245 --train.axle_load 142245"
                         " --bridge.spans 66 --bridge.damping_ratio 0 --sensors.noise off --out " +
                         dir,
                     &err),
            0)
            << err;
        const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
        fs::remove_all(dir);
        const auto t = ts.get("t"), w = ts.get("midspan_1"), x = ts.get("x_vehicle");
        EXPECT_DOUBLE_EQ(x.front(), -approach);  // the first axle carries the physical vehicle
        std::vector<double> expected(t.size());
        for (size_t k = 0; k < t.size(); ++k)
            for (double di : d) expected[k] += one.deflection(0.5 * L, t[k] - (approach + di) / v);
        const double peak = peakOf(expected);
        // several axles on the span at once: far above one axle's static deflection
        EXPECT_GT(peak, 2.0 * P * L * L * L / (48 * EI));
        EXPECT_LT(maxAbsDiff(w, expected), 0.01 * peak) << controller;
    }
}

TEST(Train, BadTrainInputIsRejected) {
    std::string err;
    EXPECT_EQ(runVrths("vbi --train wagons --out " + tempPath("train_bad1"), &err), 2);
    EXPECT_NE(err.find("train"), std::string::npos) << err;
    EXPECT_EQ(runVrths("vbi --train constant --train.physical_axle 33 --out " + tempPath("train_bad2"), &err),
              2);
    EXPECT_NE(err.find("train.physical_axle"), std::string::npos) << err;
    EXPECT_EQ(runVrths("vbi --train constant --train.bogie_spacing 30 --out " + tempPath("train_bad3"), &err),
              2);
    EXPECT_NE(err.find("train.bogie_spacing"), std::string::npos) << err;
}

// The standard model with the train on both engines: the Simbody
// BridgeCoupling force element and the monolithic Eigen model add the same
// constant axle loads. Stated tolerance 1e-5 of the peak of the wheel set and
// the midspans at the default accuracies (measured ~7e-7); the car body's
// small (0.04 mm) motion within 1e-2 of its peak (measured 1.5e-3).
TEST(Train, StandardModelWithTheTrainAgreesOnBothEngines) {
    TimeSeries ts[2];
    int i = 0;
    for (const char* engine : {"simbody", "reference"}) {
        const std::string dir = tempPath(std::string("train_std_") + engine);
        std::string err;
        ASSERT_EQ(runVrths(std::string("vbi --controller standard --train constant --engine ") + engine +
                               " --out " + dir,
                           &err),
                  0)
            << err;
        ts[i++] = TimeSeries::readCsv(dir + "/timeseries.csv");
        fs::remove_all(dir);
    }
    ASSERT_EQ(ts[0].rows(), ts[1].rows());
    // (10 m + 195 m of axles + 198.2 m) / (350/3.6 m/s) + 1 s, at 1 kHz
    EXPECT_EQ(ts[1].rows(), size_t(std::lround(((10 + 195 + 198.2) / (350 / 3.6) + 1) * 1000)) + 1);
    for (const char* col : {"x_table", "x_carbody", "midspan_1", "midspan_2", "midspan_3"}) {
        const auto a = ts[0].get(col), b = ts[1].get(col);
        EXPECT_GT(peakOf(b), 0) << col;
        EXPECT_LT(maxAbsDiff(a, b), (std::string(col) == "x_carbody" ? 1e-2 : 1e-5) * peakOf(b)) << col;
    }
}
