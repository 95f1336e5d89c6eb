// The step-response figures (models/StepMetrics.h) against analytic step
// responses whose rise time, overshoot and settling time are worked out here
// from the closed form, independently of the sampled code:
//   second order, unit DC gain, 0 < zeta < 1 (Ogata, Modern Control
//   Engineering, 5.3):
//     y(t) = 1 - e^{-zeta w t} (cos(w_d t) + zeta/sqrt(1-zeta^2) sin(w_d t)),
//     w_d = w sqrt(1-zeta^2); y'(t) = w/sqrt(1-zeta^2) e^{-zeta w t} sin(w_d t),
//   so its extrema are at t_n = n pi / w_d with |y(t_n) - 1| = M^n,
//   M = e^{-zeta pi / sqrt(1-zeta^2)} (the overshoot at n = 1);
//   first order: y(t) = 1 - e^{-t/tau}: t_r = tau ln 9, t_s(2 %) = tau ln 50.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "models/StepMetrics.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The root of f in [a, b] (f(a), f(b) of opposite signs) by bisection.
double bisect(const std::function<double(double)>& f, double a, double b) {
    const bool rising = f(a) < 0;
    for (int i = 0; i < 200; ++i) {
        const double m = 0.5 * (a + b);
        ((f(m) < 0) == rising ? a : b) = m;
    }
    return 0.5 * (a + b);
}

std::vector<double> sampled(const std::function<double(double)>& y, double Ts, double duration,
                            size_t delaySamples = 0) {
    std::vector<double> x(delaySamples, 0.0);
    for (size_t k = 0; double(k) * Ts <= duration; ++k) x.push_back(y(double(k) * Ts));
    return x;
}

}  // namespace

TEST(StepMetrics, AnUnderdampedSecondOrderSystemGivesItsAnalyticRiseOvershootAndSettling) {
    const double zeta = 0.3, w = 2 * kPi * 2.0, wd = w * std::sqrt(1 - zeta * zeta), Ts = 1e-3;
    const auto y = [&](double t) {
        return 1 - std::exp(-zeta * w * t) *
                       (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
    };
    // By hand: y rises monotonically to its first peak at pi/w_d, so each
    // level's first crossing is the root there.
    const double peakTime = kPi / wd;
    const double t10 = bisect([&](double t) { return y(t) - 0.1; }, 0, peakTime);
    const double t90 = bisect([&](double t) { return y(t) - 0.9; }, 0, peakTime);
    const double M = std::exp(-zeta * kPi / std::sqrt(1 - zeta * zeta));  // 0.3723
    // The last extremum outside the 2 % band: M^3 = 0.0516 > 0.02 > M^4 = 0.0192;
    // y leaves the band for good between t_3 and t_4.
    ASSERT_GT(std::pow(M, 3), 0.02);
    ASSERT_LT(std::pow(M, 4), 0.02);
    const double t3 = 3 * kPi / wd, t4 = 4 * kPi / wd;
    const double settling = bisect([&](double t) { return std::abs(y(t) - 1) - 0.02; }, t3, t4);

    const StepResponse s = stepResponse(sampled(y, Ts, 10.0), Ts, 0, 1.0);
    EXPECT_NEAR(s.riseTime, t90 - t10, 1e-5);
    EXPECT_NEAR(s.overshootPercent, 100 * M, 1e-3);  // the sampled peak within 1e-5 of y(pi/w_d)
    EXPECT_NEAR(s.settlingTime, settling, 1e-5);
    EXPECT_NEAR(s.finalValue, 1.0, 1e-12);
    EXPECT_NEAR(s.steadyStateError, 0.0, 1e-12);
    // The roots above, by hand: t_r = 0.10515 s, M_p = 37.23 %, t_s = 0.89366 s (the
    // textbook's estimates (0.8 + 2.5 zeta)/w = 0.123 s and 4/(zeta w) = 1.06 s are rougher).
    EXPECT_NEAR(t90 - t10, 0.10515, 1e-5);
    EXPECT_NEAR(100 * M, 37.23, 1e-2);
    EXPECT_NEAR(settling, 0.89366, 1e-5);
}

TEST(StepMetrics, AFirstOrderLagRisesInTauLn9AndSettlesInTauLn50WithoutOvershoot) {
    const double tau = 0.05, Ts = 1e-3;
    const auto y = [&](double t) { return 0.95 * (1 - std::exp(-t / tau)); };  // 5 % short of the step
    const StepResponse s = stepResponse(sampled(y, Ts, 2.0), Ts, 0, 1.0);
    EXPECT_NEAR(s.riseTime, tau * std::log(9.0), 1e-5);
    EXPECT_NEAR(s.overshootPercent, 0.0, 1e-9);               // the final value's mean rounds, nothing more
    EXPECT_NEAR(s.settlingTime, tau * std::log(50.0), 1e-5);  // relative to its own final value
    EXPECT_NEAR(s.finalValue, 0.95, 1e-12);
    EXPECT_NEAR(s.steadyStateError, 0.05, 1e-12);
}

TEST(StepMetrics, TimesCountFromTheReferencesStepAndAFlatResponseHasNoFigures) {
    const double tau = 0.05, Ts = 1e-3, A = 1e-3;
    const auto y = [&](double t) { return A * (1 - std::exp(-t / tau)); };
    std::vector<double> xm = sampled(y, Ts, 2.0, 7), xr(xm.size(), A);
    for (size_t k = 0; k < 7; ++k) xr[k] = 0;  // the step at sample 7, where the response starts
    const StepResponse s = stepResponseToReference(xm, xr, Ts);
    EXPECT_NEAR(s.riseTime, tau * std::log(9.0), 1e-5);
    EXPECT_NEAR(s.settlingTime, tau * std::log(50.0), 1e-5);
    EXPECT_NEAR(s.steadyStateError, 0.0, 1e-15);

    const StepResponse still = stepResponseToReference(std::vector<double>(xr.size(), 0.0), xr, Ts);
    EXPECT_TRUE(std::isnan(still.riseTime));
    EXPECT_TRUE(std::isnan(still.overshootPercent));
    EXPECT_TRUE(std::isnan(still.settlingTime));
    EXPECT_EQ(still.steadyStateError, A);
    // Still ringing outside the band at the last sample: not settled.
    std::vector<double> ringing = xm;
    ringing.back() = 2 * A;
    EXPECT_TRUE(std::isnan(stepResponseToReference(ringing, xr, Ts).settlingTime));
    EXPECT_THROW(stepResponse({}, Ts, 0, A), std::invalid_argument);
}
