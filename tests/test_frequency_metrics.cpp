// FEI and TI (docs/MODEL.md section 9) against signals with known answers: a pure
// delay, a scaled copy, a sine with a known phase shift, identical and
// lagging signals.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/FrequencyMetrics.h"
#include "models/Parameters.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The default chirp (0.1-5 Hz, 20 s, 5 mm) sampled at Ts.
std::vector<double> chirp(double Ts) {
    const ChirpParams c;
    std::vector<double> x;
    for (long k = 0; k <= std::lround(c.duration / Ts); ++k) x.push_back(c.at(double(k) * Ts));
    return x;
}

std::vector<double> delayed(const std::vector<double>& x, int d) {
    std::vector<double> y(x.size(), 0.0);
    for (size_t i = size_t(d); i < x.size(); ++i) y[i] = x[i - size_t(d)];
    return y;
}

}  // namespace

TEST(Fei, PureDelayOfDSamplesGivesDelayDTsAndUnitAmplitude) {
    const double Ts = 1e-3;
    const std::vector<double> xd = chirp(Ts);
    for (int d : {1, 5, 10, 20, 40}) {
        const FrequencyEvaluation e = frequencyEvaluationIndex(delayed(xd, d), xd, Ts);
        // The index averages the phasors e^{-j 2 pi f d Ts} over the chirp's
        // nearly uniform spread of f in [f0, f1], so the delay is recovered
        // closely and |FEI| = |sinc(pi (f1 - f0) d Ts)| (independent result).
        const double tau = d * Ts, x = kPi * (5.0 - 0.1) * tau;
        EXPECT_NEAR(e.delayMs, tau * 1e3, 0.005 * tau * 1e3) << d;
        EXPECT_NEAR(e.amplitude, std::sin(x) / x, 1e-3) << d;
        EXPECT_LT(e.phaseDeg, 0.0);
    }
    // The equivalent frequency of a linear 0.1-5 Hz chirp is near its middle.
    const FrequencyEvaluation e = frequencyEvaluationIndex(xd, xd, Ts);
    EXPECT_NEAR(e.equivalentFrequency, 2.55, 0.1);
    EXPECT_NEAR(e.amplitude, 1.0, 1e-12);
    EXPECT_NEAR(e.delayMs, 0.0, 1e-9);
}

TEST(Fei, ScaledSignalGivesAmplitudeScaleAndZeroPhase) {
    const double Ts = 1e-3;
    const std::vector<double> xd = chirp(Ts);
    for (double scale : {0.5, 0.89, 1.3}) {
        std::vector<double> xm(xd);
        for (double& v : xm) v *= scale;
        const FrequencyEvaluation e = frequencyEvaluationIndex(xm, xd, Ts);
        EXPECT_NEAR(e.amplitude, scale, 1e-12);
        EXPECT_NEAR(e.phaseDeg, 0.0, 1e-9);
    }
}

TEST(Fei, SineWithWholePeriodsGivesItsExactPhaseShift) {
    // 4 Hz over exactly 2 s at 1 kHz: one DFT bin, no leakage, phase -30 deg.
    const double Ts = 1e-3, f = 4.0, phi = -30.0 * kPi / 180;
    std::vector<double> xd, xm;
    for (int k = 0; k < 2000; ++k) {
        xd.push_back(std::sin(2 * kPi * f * k * Ts));
        xm.push_back(0.8 * std::sin(2 * kPi * f * k * Ts + phi));
    }
    const FrequencyEvaluation e = frequencyEvaluationIndex(xm, xd, Ts);
    EXPECT_NEAR(e.phaseDeg, -30.0, 1e-9);
    EXPECT_NEAR(e.amplitude, 0.8, 1e-12);
    EXPECT_NEAR(e.equivalentFrequency, 4.0, 1e-12);
    EXPECT_NEAR(e.delayMs, 30.0 / 360.0 / f * 1e3, 1e-9);
}

TEST(Fei, RejectsBadInput) {
    EXPECT_THROW(frequencyEvaluationIndex({1, 2}, {1, 2, 3}, 1e-3), std::invalid_argument);
    EXPECT_THROW(frequencyEvaluationIndex({1, 2, 3}, {0, 0, 0}, 1e-3), std::invalid_argument);
}

TEST(TrackingIndicator, ZeroForIdenticalPositiveWhenLaggingNegativeWhenLeading) {
    const double Ts = 1e-3;
    const std::vector<double> xd = chirp(Ts);
    EXPECT_EQ(trackingIndicator(xd, xd), 0.0);
    const double lag = trackingIndicator(delayed(xd, 10), xd);
    EXPECT_GT(lag, 0.0);
    EXPECT_LT(trackingIndicator(xd, delayed(xd, 10)), 0.0);  // x_m leads
    // Sine of amplitude a lagging by delta: per period (x_d, x_m) runs once
    // round an ellipse of area pi a^2 sin(delta) (Green: 1/2 (A - TA) = area).
    std::vector<double> sd, sm;
    const double a = 2e-3, delta = 0.2, f = 2.0;
    for (int k = 0; k <= 3000; ++k) {  // 6 periods
        sd.push_back(a * std::sin(2 * kPi * f * k * Ts));
        sm.push_back(a * std::sin(2 * kPi * f * k * Ts - delta));
    }
    EXPECT_NEAR(trackingIndicator(sm, sd), 6 * kPi * a * a * std::sin(delta), 1e-3 * 6 * kPi * a * a);
    EXPECT_GT(trackingIndicator(delayed(xd, 20), xd), lag);  // more lag, more area
}
