// The loop analysis (controllers/LoopAnalysis.h) against loops whose margins
// and noise gain are derived by hand here.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "controllers/LoopAnalysis.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;

// u[k] = -K x_meas[k-1]: a proportional law one sample late.
class DelayedGain : public Controller {
public:
    explicit DelayedGain(double K) : m_K(K) {}
    double update(double, const Measurement& y) override {
        const double u = -m_K * m_last;
        m_last = y.x_table;
        return u;
    }

private:
    double m_K, m_last = 0;
};

// u[k] = -K x_meas[k-1] - G F_meas[k-1]: the same, reading the load cell too.
class DelayedTwoGain : public Controller {
public:
    DelayedTwoGain(double K, double G) : m_K(K), m_G(G) {}
    double update(double, const Measurement& y) override {
        const double u = -m_K * m_x - m_G * m_F;
        m_x = y.x_table;
        m_F = y.F_actuator;
        return u;
    }

private:
    double m_K, m_G, m_x = 0, m_F = 0;
};

// The plant x[k+1] = x[k] + g T u[k] (a sampled integrator), read as x.
SampledTablePlant integrator(double g, double T) {
    SampledTablePlant p;
    p.Phi = Eigen::MatrixXd::Identity(1, 1);
    p.Gamma = Eigen::VectorXd::Constant(1, g * T);
    p.Cx = Eigen::RowVectorXd::Constant(1, 1.0);
    p.Ca = Eigen::RowVectorXd::Zero(1);
    p.Ts = T;
    return p;
}

}  // namespace

// L(z) = c / (z (z - 1)), c = K g T. With z = e^{iwT}:
//   |L| = c / (2 sin(wT/2)),   arg L = -pi/2 - 3 wT/2.
// Phase crossover at wT = pi/3 (f_s/6), |L| = c: GM = -20 log10 c.
// Gain crossover at 2 sin(w_c T/2) = c: PM = pi/2 - 3 w_c T/2, DM = PM / w_c.
TEST(LoopAnalysis, MarginsOfASampledIntegratorWithADelayedGainAreTheHandDerivedOnes) {
    const double T = 1e-3, g = 100.0, K = 2.0, c = K * g * T;  // c = 0.2
    const SampledTablePlant p = integrator(g, T);
    const ControllerMaker make = [K] { return std::make_unique<DelayedGain>(K); };

    const double w = 2 * kPi * 30.0;
    const std::complex<double> z = std::polar(1.0, w * T);
    const std::complex<double> expected = c / (z * (z - 1.0));
    const std::complex<double> L = loopGainAt(make, p, 30.0);
    EXPECT_NEAR(std::abs(L - expected), 0.0, 1e-9 * std::abs(expected));

    const LoopMargins m = loopMargins(make, p);
    const double wc = 2.0 / T * std::asin(c / 2.0);
    const double pm = kPi / 2 - 1.5 * wc * T;
    EXPECT_NEAR(m.gainDb, -20 * std::log10(c), 1e-6);
    EXPECT_NEAR(m.phaseCrossoverHz, 1.0 / (6 * T), 1e-3);
    EXPECT_NEAR(m.phaseDeg, pm * 180 / kPi, 1e-5);
    EXPECT_NEAR(m.gainCrossoverHz, wc / (2 * kPi), 1e-4);
    EXPECT_NEAR(m.delayMs, 1e3 * pm / wc, 1e-5);
    // |S| = 1/|1 + L| on a dense grid of this closed form.
    double peak = 0;
    for (int i = 1; i < 200000; ++i) {
        const double wi = kPi / T * i / 200000.0;
        const std::complex<double> zi = std::polar(1.0, wi * T);
        peak = std::max(peak, 1.0 / std::abs(1.0 + c / (zi * (zi - 1.0))));
    }
    EXPECT_NEAR(m.sensitivityPeakDb, 20 * std::log10(peak), 1e-4);
}

// A law that never acts (none): no crossover, infinite margins, S = 1.
TEST(LoopAnalysis, ALoopWithoutGainHasInfiniteMargins) {
    const SampledTablePlant p = SampledTablePlant::ofEq5(LinearModelParams(), 1e-3);
    const LoopMargins m = loopMargins([] { return std::make_unique<DelayedGain>(0.0); }, p);
    EXPECT_TRUE(std::isinf(m.gainDb) && std::isinf(m.phaseDeg) && std::isinf(m.delayMs));
    EXPECT_NEAR(m.sensitivityPeakDb, 0.0, 1e-12);
}

// Closed loop x[k+1] = x[k] - c x[k-1] with an LVDT impulse sigma at k = 0:
// u[k] = -K (x_meas[k-1]); u[1] = -K sigma, then u follows
// x[k+1] = x[k] + gT u[k], u[k+1] = -K x[k]. Its energy sum u^2 is summed
// here by the recursion itself (a different code path: no controller, no
// plant object), and sigma only on the LVDT (a = F = 0 here).
TEST(LoopAnalysis, CommandNoiseIsTheImpulseEnergyOfTheClosedLoop) {
    const double T = 1e-3, g = 100.0, K = 2.0, sigma = 1e-5;
    SensorParams s;
    s.displacementRms = sigma;
    s.accelerationRms = 0.3;  // the plant has no acceleration reading (Ca = 0): 0.3 must not count
    s.forceRms = 20;          // nor the load cell (m_t = 0)
    const double rms = commandNoiseRms([K] { return std::make_unique<DelayedGain>(K); }, integrator(g, T), s);
    double x = 0, meas = sigma, energy = 0;  // meas: the reading the law uses at the next sample
    for (int k = 0; k < 100000; ++k) {
        const double u = -K * (k == 0 ? 0.0 : meas);
        meas = x + (k == 0 ? sigma : 0.0);
        energy += u * u;
        x += g * T * u;
    }
    EXPECT_NEAR(rms, std::sqrt(energy), 1e-9 * std::sqrt(energy));
    s.noise = false;
    EXPECT_EQ(commandNoiseRms([K] { return std::make_unique<DelayedGain>(K); }, integrator(g, T), s), 0.0);
}

// sensors.noise_streams = shared: the load cell's noise is the LVDT's
// scaled, so the command's noise is the response to both impulses at once
// (sigma_x on x and sigma_F on F at k = 0), not the root-sum-square of the
// two apart. The same loop as above with the law reading F as well (the
// integrator's F reading is 0: the impulse alone), summed by its recursion.
TEST(LoopAnalysis, SharedNoiseStreamsAddTheLvdtAndLoadCellResponsesBeforeSquaring) {
    const double T = 1e-3, g = 100.0, K = 2.0, G = 5e-7;
    SensorParams s;
    s.displacementRms = 1e-5;
    s.accelerationRms = 0;
    s.forceRms = 20;
    const auto energyOf = [&](double sx, double sF) {
        double x = 0, meas = 0, force = 0, energy = 0;
        for (int k = 0; k < 100000; ++k) {
            const double u = -K * meas - G * force;
            meas = x + (k == 0 ? sx : 0.0);
            force = k == 0 ? sF : 0.0;
            energy += u * u;
            x += g * T * u;
        }
        return energy;
    };
    const auto make = [K, G] { return std::make_unique<DelayedTwoGain>(K, G); };
    const double apart = std::sqrt(energyOf(s.displacementRms, 0) + energyOf(0, s.forceRms));
    const double together = std::sqrt(energyOf(s.displacementRms, s.forceRms));
    ASSERT_GT(std::abs(together - apart), 0.1 * apart);  // the case tells the two apart
    EXPECT_NEAR(commandNoiseRms(make, integrator(g, T), s), apart, 1e-9 * apart);
    s.streams = NoiseStreams::Shared;
    EXPECT_NEAR(commandNoiseRms(make, integrator(g, T), s), together, 1e-9 * together);
}
