// The key formulas against values written out in the test from the closed-form
// math (never from the code under test): J1-J3 of docs/MODEL.md section 9 on
// analytic signals and the window merge, the drc compensator's Tustin
// coefficients (section 5), and Eq. 13's p_L' at p_L = +-p_s/2 on both
// engines (the Simbody element and the Eigen reference model). Each is
// tight enough that a 1 % change of the formula fails.
#include <Simbody.h>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "controllers/Controller.h"
#include "controllers/DrcController.h"
#include "forces/HydraulicActuator.h"
#include "models/Config.h"
#include "models/Metrics.h"
#include "models/ReferenceModel.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A smooth, nearly band-limited test signal: 1.3, 2.9 and 4.7 Hz under a
/// Hann taper that vanishes at both ends of [0, duration], so a shifted copy
/// loses nothing at the edges; plus `offset` inside the interval.
double smoothSignal(double t, double duration, double offset) {
    if (t <= 0 || t >= duration) return 0.0;
    const double w = std::pow(std::sin(kPi * t / duration), 2);
    return offset + w * (4e-3 * std::sin(2 * kPi * 1.3 * t) + 2e-3 * std::sin(2 * kPi * 2.9 * t + 0.7) +
                         1e-3 * std::sin(2 * kPi * 4.7 * t + 1.9));
}

struct Pair {
    std::vector<double> xm, xd;
};

/// x_d sampled at t_i = i Ts, and x_m(t) = x_d(t - D) evaluated analytically.
Pair delayedPair(double delaySamples, double Ts, long n, double offset = 0.0) {
    Pair p;
    const double duration = double(n - 1) * Ts;
    for (long i = 0; i < n; ++i) {
        const double t = double(i) * Ts;
        p.xd.push_back(smoothSignal(t, duration, offset));
        p.xm.push_back(smoothSignal(t - delaySamples * Ts, duration, offset));
    }
    return p;
}

}  // namespace

// ---------------------------------------------------------------- J1-J3

TEST(Formulas, J1OfAKnownFractionalDelay) {
    // x_m(t) = x_d(t - 3.4 Ts): J1 = 3.4 Ts in ms, positive when x_m lags; and
    // -3.4 Ts for x_m leading, 0.25 Ts for a quarter sample. The parabola
    // through the correlation's peak is exact for a parabolic peak; the
    // peak's quartic term leaves a bias of order (w Ts)^2 of a sample
    // (measured 1.4e-6 of J1 at 3.4 samples, 2.5e-5 at 0.25). Tolerance
    // 1e-4 of J1: a 1 % change fails, and so does the refinement left out (3 ms).
    const double Ts = 1e-3;
    for (double D : {3.4, -3.4, 0.25}) {
        const Pair p = delayedPair(D, Ts, 4001);
        const double expected = D * Ts * 1e3;  // [ms]
        EXPECT_NEAR(delayJ1(p.xm, p.xd, Ts, 0.25), expected, 1e-4 * std::abs(expected)) << "D " << D;
    }
}

namespace {

/// A random-ish signal known at every t: eight sines of random frequency
/// (0.5-40 Hz), amplitude and phase under a Hann taper over [0, duration],
/// drawn from a fixed-seed mt19937's raw output (the same on every platform).
struct RandomishSignal {
    explicit RandomishSignal(double duration) : duration(duration) {
        std::mt19937 draw(20261224u);
        const auto unit = [&draw] { return double(draw()) / 4294967296.0; };  // [0, 1)
        for (int k = 0; k < 8; ++k) {
            frequency.push_back(0.5 + 39.5 * unit());
            amplitude.push_back(1e-3 * (0.2 + unit()));
            phase.push_back(2 * kPi * unit());
        }
    }
    double operator()(double t) const {
        if (t <= 0 || t >= duration) return 0.0;
        double x = 0;
        for (size_t k = 0; k < frequency.size(); ++k)
            x += amplitude[k] * std::sin(2 * kPi * frequency[k] * t + phase[k]);
        return std::pow(std::sin(kPi * t / duration), 2) * x;
    }
    double duration;
    std::vector<double> frequency, amplitude, phase;
};

/// The cross-correlation at one lag, summed directly: sum over every i with
/// both samples present of xm[i + L] xd[i].
double directCorrelation(const std::vector<double>& xm, const std::vector<double>& xd, long L) {
    double s = 0;
    for (long i = 0; i < long(xd.size()); ++i)
        if (i + L >= 0 && i + L < long(xm.size())) s += xm[size_t(i + L)] * xd[size_t(i)];
    return s;
}

/// J1 as MODEL.md section 9 defines it, by direct sums at every lag: the
/// largest r(L) over |L| <= maxLag (the first from -maxLag; lag 0 unless
/// another is strictly larger), then the vertex of the parabola through it
/// and its neighbours when it is inside the range and the parabola opens down.
double directJ1(const std::vector<double>& xm, const std::vector<double>& xd, double Ts, long maxLag) {
    std::vector<double> r;
    for (long L = -maxLag; L <= maxLag; ++L) r.push_back(directCorrelation(xm, xd, L));
    long best = 0;
    for (long L = -maxLag; L <= maxLag; ++L)
        if (r[size_t(L + maxLag)] > r[size_t(best + maxLag)]) best = L;
    double vertex = double(best);
    if (best > -maxLag && best < maxLag) {
        const double a = r[size_t(best - 1 + maxLag)], b = r[size_t(best + maxLag)],
                     c = r[size_t(best + 1 + maxLag)];
        if (a - 2 * b + c < 0) vertex += 0.5 * (a - c) / (a - 2 * b + c);
    }
    return vertex * Ts * 1e3;
}

}  // namespace

TEST(Formulas, J1ByFftIsTheDirectSearchOnARandomishSignal) {
    // x_m(t) = x(t - D Ts) of a random-ish x, for delays of whole and
    // fractional samples both ways (D < 0: x_m leads, the peak at a negative
    // lag). delayJ1 (the correlation by FFT, models/Metrics.cpp) against the
    // direct sums at every lag written out above: the same J1 to 1e-9 ms; and
    // the FFT's correlation itself against the direct sum at every lag, to
    // 1e-12 of |x_m| |x_d| (its rounding is ~1e-15 log2 N). Lengths and lags
    // that give one block and many (the FFT's 16..4096 samples), lag 0 and
    // the largest lag n - 1.
    const double Ts = 1e-3;
    struct Trial {
        long n;
        double D;     // delay [samples]
        long maxLag;  // [samples]
    };
    for (const Trial& trial :
         {Trial{3001, 7.3, 250}, Trial{3001, -12.6, 250}, Trial{3001, 40.0, 250}, Trial{3001, -0.45, 20},
          Trial{400, 5.5, 399}, Trial{257, -3.2, 0}, Trial{5000, 2.25, 100}}) {
        const RandomishSignal x(double(trial.n - 1) * Ts);
        std::vector<double> xm, xd;
        for (long i = 0; i < trial.n; ++i) {
            xd.push_back(x(double(i) * Ts));
            xm.push_back(x((double(i) - trial.D) * Ts));
        }
        SCOPED_TRACE("n " + std::to_string(trial.n) + ", D " + std::to_string(trial.D) + ", lags " +
                     std::to_string(trial.maxLag));
        const double expected = directJ1(xm, xd, Ts, trial.maxLag);
        EXPECT_NEAR(delayJ1(xm, xd, Ts, double(trial.maxLag) * Ts), expected, 1e-9);
        if (trial.maxLag > 0)  // the random-ish signal's delay is found (to its parabola's bias)
            EXPECT_NEAR(expected, trial.D * Ts * 1e3, 0.05 * Ts * 1e3);

        double normM = 0, normD = 0;
        for (long i = 0; i < trial.n; ++i) {
            normM += xm[size_t(i)] * xm[size_t(i)];
            normD += xd[size_t(i)] * xd[size_t(i)];
        }
        const std::vector<double> r = crossCorrelation(xm, xd, trial.maxLag);
        ASSERT_EQ(long(r.size()), 2 * trial.maxLag + 1);
        double worst = 0;
        for (long L = -trial.maxLag; L <= trial.maxLag; ++L)
            worst = std::max(worst, std::abs(r[size_t(L + trial.maxLag)] - directCorrelation(xm, xd, L)));
        EXPECT_LT(worst, 1e-12 * std::sqrt(normM * normD));
    }
}

TEST(Formulas, J2OfAScaledSignalIsHundredEpsilon) {
    // x_m = (1 + eps) x_d: e = eps x_d, so sigma(e) = eps sigma(x_d) and
    // J2 = 100 eps exactly (x_d has a mean: sigma removes it from both).
    const Pair p = delayedPair(0, 1e-3, 2001, 1e-3);
    for (double eps : {0.03, -0.2}) {
        std::vector<double> xm(p.xd.size());
        for (size_t i = 0; i < xm.size(); ++i) xm[i] = (1 + eps) * p.xd[i];
        EXPECT_NEAR(nrmsJ2(xm, p.xd), 100 * std::abs(eps), 1e-12 * 100) << eps;
        // J3 = 100 |eps| max|x_d| / max|x_d|.
        EXPECT_NEAR(peakJ3(xm, p.xd), 100 * std::abs(eps), 1e-12 * 100) << eps;
    }
}

TEST(Formulas, J2AndJ3OfAnOffsetSignal) {
    // x_m = x_d + c: e = c is constant, sigma(e) = 0 (the mean is removed;
    // an RMS error would give c / RMS(x_d)) so J2 = 0; J3 = 100 |c| / max|x_d|
    // with max|x_d| over the samples.
    const Pair p = delayedPair(0, 1e-3, 2001, 1e-3);
    double peak = 0;
    for (double v : p.xd) peak = std::max(peak, std::abs(v));
    const double c = 2.5e-4;
    std::vector<double> xm(p.xd.size());
    for (size_t i = 0; i < xm.size(); ++i) xm[i] = p.xd[i] + c;
    EXPECT_NEAR(nrmsJ2(xm, p.xd), 0.0, 1e-9);
    EXPECT_NEAR(peakJ3(xm, p.xd), 100 * c / peak, 1e-12 * 100 * c / peak);
}

TEST(Formulas, J2AndJ3OfADelayedStep) {
    // x_d: a step of height A at sample s (n samples, a fraction q = (n - s)/n
    // of them at A); x_m: the same step m samples later. e = -A on m samples,
    // 0 elsewhere: sigma(e)^2 = A^2 (m/n)(1 - m/n), sigma(x_d)^2 = A^2 q (1 - q),
    // J2 = 100 sqrt((m/n)(1 - m/n) / (q (1 - q))), J3 = 100 A / A = 100.
    const long n = 1000, s = 300, m = 7;
    const double A = 5e-3;
    std::vector<double> xd(n, 0.0), xm(n, 0.0);
    for (long i = s; i < n; ++i) xd[size_t(i)] = A;
    for (long i = s + m; i < n; ++i) xm[size_t(i)] = A;
    const double fe = double(m) / n, q = double(n - s) / n;
    EXPECT_NEAR(nrmsJ2(xm, xd), 100 * std::sqrt(fe * (1 - fe) / (q * (1 - q))), 1e-10);
    EXPECT_NEAR(peakJ3(xm, xd), 100.0, 1e-10);
}

TEST(Formulas, AFlatReferenceGivesNaNNotPerfectTracking) {
    // A large error against a reference that does not move has no scale:
    // NaN (metrics.json null), never 0 %.
    const std::vector<double> zero(500, 0.0), constant(500, 2e-3);
    std::vector<double> xm(500);
    for (size_t i = 0; i < xm.size(); ++i) xm[i] = 1e-2 * std::sin(0.05 * double(i));
    EXPECT_TRUE(std::isnan(nrmsJ2(xm, zero)));
    EXPECT_TRUE(std::isnan(peakJ3(xm, zero)));
    EXPECT_TRUE(std::isnan(delayJ1(xm, zero, 1e-3, 0.25)));
    EXPECT_TRUE(std::isnan(nrmsJ2(xm, constant)));  // sigma(x_d) = 0
    EXPECT_TRUE(std::isnan(delayJ1(xm, constant, 1e-3, 0.25)));
    double maxError = 0;  // max|x_d| = 2e-3 > 0: J3 is defined
    for (double v : xm) maxError = std::max(maxError, std::abs(v - 2e-3));
    EXPECT_NEAR(peakJ3(xm, constant), 100 * maxError / 2e-3, 1e-12 * 100 * maxError / 2e-3);
    WindowedTracking w;
    w.add({xm.begin(), xm.begin() + 200}, {zero.begin(), zero.begin() + 200});
    w.add({xm.begin() + 200, xm.end()}, {zero.begin() + 200, zero.end()});
    EXPECT_TRUE(std::isnan(w.J2()));
    EXPECT_TRUE(std::isnan(w.J3()));
    // A constant non-zero reference over windows: the windows' means carry
    // rounding, so sigma(x_d) may come out a hair above 0; still NaN.
    WindowedTracking c;
    c.add({xm.begin(), xm.begin() + 173}, {constant.begin(), constant.begin() + 173});
    c.add({xm.begin() + 173, xm.end()}, {constant.begin() + 173, constant.end()});
    EXPECT_TRUE(std::isnan(c.J2()));
    EXPECT_NEAR(c.J3(), peakJ3(xm, constant), 1e-12 * peakJ3(xm, constant));
}

TEST(Formulas, WindowMergeEqualsPooledMomentsByHand) {
    // Two windows, e = x_m - x_d = {1, 3} and {2, 6, 10}; x_d = {0, 2} and {4, 4, 8}.
    //   e:   n_a = 2, mu_a = 2, M_a = 2;  n_b = 3, mu_b = 6, M_b = 32;  delta = 4
    //        M_e = 2 + 32 + 4^2 * 2 * 3 / 5 = 53.2  (= sum (e_i - 4.4)^2 directly)
    //   x_d: n_a = 2, mu_a = 1, M_a = 2;  n_b = 3, mu_b = 16/3, M_b = 96/9;  delta = 13/3
    //        M_d = 2 + 96/9 + (13/3)^2 * 2 * 3 / 5 = 35.2  (= sum (x_d,i - 3.6)^2)
    // J2 = 100 sqrt(53.2 / 35.2); J3 = 100 max|e| / max|x_d| = 100 * 10 / 8.
    WindowedTracking w;
    w.add({1, 5}, {0, 2});
    w.add({6, 10, 18}, {4, 4, 8});
    EXPECT_NEAR(w.J2(), 100 * std::sqrt(53.2 / 35.2), 1e-12);
    EXPECT_NEAR(w.J3(), 125.0, 1e-12);
}

TEST(Formulas, WindowMergeEqualsTheWholeSeries) {
    // Unequal windows (1 to 997 rows) of a delayed signal: the merged J2, J3
    // equal nrmsJ2, peakJ3 of the whole series up to rounding.
    const Pair p = delayedPair(4.6, 1e-3, 5001);
    Pair q = p;
    for (size_t i = 0; i < q.xm.size(); ++i) q.xm[i] = 1.02 * p.xm[i] + 3e-4;  // gain and offset errors too
    WindowedTracking w;
    size_t first = 0;
    for (size_t len : {1u, 997u, 13u, 2000u, 490u, 1u, 1499u}) {
        w.add({q.xm.begin() + long(first), q.xm.begin() + long(first + len)},
              {q.xd.begin() + long(first), q.xd.begin() + long(first + len)});
        first += len;
    }
    ASSERT_EQ(first, q.xm.size());
    const double J2 = nrmsJ2(q.xm, q.xd), J3 = peakJ3(q.xm, q.xd);
    EXPECT_GT(J2, 5.0);
    EXPECT_NEAR(w.J2(), J2, 1e-10 * J2);
    EXPECT_NEAR(w.J3(), J3, 1e-12 * J3);
}

// ---------------------------------------------------------------- drc's Tustin coefficients

TEST(Formulas, DrcCompensatorIsTheTustinMapOfItsTransferFunction) {
    // H(s) = -(s + a0) / ((T s + 1) m_t b3) (docs/MODEL.md section 5, no
    // prewarping). With s = c (1 - q)/(1 + q), c = 2/Ts, q = z^-1, multiplied
    // through by (1 + q):
    //   N(q) = -[(c + a0) + (a0 - c) q] / (m_t b3),   D(q) = (T c + 1) + (1 - T c) q,
    // and normalized by D's constant term:
    //   b0 = -(c + a0) / ((T c + 1) m_t b3),  b1 = (c - a0) / ((T c + 1) m_t b3),
    //   a1 = (1 - T c) / (1 + T c).
    const auto check = [](const DisturbanceCompensator& comp, double a0, double mt, double b3, double T,
                          double Ts, const char* what) {
        const double c = 2 / Ts;
        const double b0 = -(c + a0) / ((T * c + 1) * mt * b3), b1 = (c - a0) / ((T * c + 1) * mt * b3);
        const double a1 = (1 - T * c) / (1 + T * c);
        const auto& num = comp.filter().numerator();
        const auto& den = comp.filter().denominator();
        ASSERT_EQ(num.size(), 2u) << what;
        ASSERT_EQ(den.size(), 2u) << what;
        EXPECT_NEAR(num[0], b0, 1e-12 * std::abs(b0)) << what;
        EXPECT_NEAR(num[1], b1, 1e-12 * std::abs(b1)) << what;
        EXPECT_NEAR(den[0], 1.0, 1e-12) << what;
        EXPECT_NEAR(den[1], a1, 1e-12 * std::abs(a1)) << what;
    };
    // The compensator on its own, at other rates and time constants.
    check(DisturbanceCompensator(815.2483, 578.57, 1.5213e6, 0.002, 1e-3), 815.2483, 578.57, 1.5213e6, 0.002,
          1e-3, "T 2 ms, 1 kHz");
    check(DisturbanceCompensator(802.4, 600.0, 1.4e6, 0.0005, 1.0 / 4096), 802.4, 600.0, 1.4e6, 0.0005,
          1.0 / 4096, "T 0.5 ms, 4096 Hz");
    // `drc` as registered, from the defaults: a0 = |a33| = 815.2483 1/s,
    // m_t = 578.57 kg, b3 = 1.5213e6 1/s^3 (Eq. 5, docs/MODEL.md sections 1, 3)
    // and T = 2 ms.
    ControllerRegistry::instance();
    const Config cfg;
    const DrcController drc(controllerContext("drc", cfg, 1e-3));
    check(drc.compensator(), 815.2483, 578.57, 1.5213e6, 0.002, 1e-3, "drc defaults");
}

// ---------------------------------------------------------------- Eq. 13 at p_L = +-p_s/2

namespace {

/// Tab. 2, written here (docs/MODEL.md section 1), not read from the defaults.
TableParams tableTwo() {
    TableParams t;
    t.valveGain = 0.0024;      // C_d w k_sv [SI]
    t.kp = 0.25;               // k_p [-]
    t.supplyPressure = 2.7e7;  // p_s [Pa]
    t.oilDensity = 860.0;      // rho [kg/m^3]
    t.pistonArea = 3.225e-3;   // A_p [m^2]
    t.leakage = 2.87e-10;      // C_tl [m^3/(s Pa)]
    t.volume = 1.116e-3;       // V_t [m^3]
    t.bulkModulus = 7.8e8;     // beta_e [Pa]
    t.platenMass = 578.57;     // m_t [kg]
    return t;
}

struct ValveCase {
    double pL, e;     // load pressure [Pa], spool error u - x1 [m]
    double expected;  // p_L' [Pa/s] from the formula below
    const char* name;
};

/// x1 = 0.5 mm, x2 = 0.02 m/s and the four cases of p_L = +-p_s/2 and
/// u - x1 = +-1 mm. Eq. 13 with Tab. 2:
///   p_L' = -(4 beta_e / V_t)(A_p x2 + C_tl p_L)
///          + (4 beta_e / V_t)(C_d w k_sv) k_p (u - x1) sqrt((p_s - sgn(u - x1) p_L) / rho)
/// whose square-root argument is p_s/2 when sgn(u - x1) and p_L agree, 3 p_s/2
/// when they differ.
constexpr double kX1 = 0.5e-3, kX2 = 0.02;
std::vector<ValveCase> valveCases() {
    const double beta = 7.8e8, Vt = 1.116e-3, Ap = 3.225e-3, Ctl = 2.87e-10, valve = 0.0024, kp = 0.25;
    const double ps = 2.7e7, rho = 860.0, c = 4 * beta / Vt;
    const auto rate = [&](double pL, double e, double sqrtArgument) {
        return -c * (Ap * kX2 + Ctl * pL) + c * valve * kp * e * std::sqrt(sqrtArgument / rho);
    };
    return {{ps / 2, 1e-3, rate(ps / 2, 1e-3, ps / 2), "p_L = +p_s/2, u - x1 > 0"},
            {-ps / 2, 1e-3, rate(-ps / 2, 1e-3, 3 * ps / 2), "p_L = -p_s/2, u - x1 > 0"},
            {ps / 2, -1e-3, rate(ps / 2, -1e-3, 3 * ps / 2), "p_L = +p_s/2, u - x1 < 0"},
            {-ps / 2, -1e-3, rate(-ps / 2, -1e-3, ps / 2), "p_L = -p_s/2, u - x1 < 0"}};
}

}  // namespace

TEST(Formulas, Eq13PressureRateAtHalfSupplyPressureOnTheReferenceModel) {
    PlantParams plant;
    plant.table = tableTwo();
    plant.specimen = SpecimenKind::Off;  // x = [x1, x2, p_L]
    const ReferenceModel model(plant);
    for (const ValveCase& v : valveCases()) {
        const double x[3] = {kX1, kX2, v.pL};
        double dx[3] = {0, 0, 0};
        const double u = kX1 + v.e;
        EXPECT_EQ(model.derivative(x, &u, dx), 0) << v.name;
        EXPECT_NEAR(dx[2], v.expected, 1e-12 * std::abs(v.expected)) << v.name;
    }
}

TEST(Formulas, Eq13PressureRateAtHalfSupplyPressureOnTheSimbodyElement) {
    using namespace SimTK;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Slider platen(matter.updGround(), Transform(),
                                 Body::Rigid(MassProperties(578.57, Vec3(0), UnitInertia(1))), Transform());
    auto* actuator = new HydraulicActuator(forces, platen, tableTwo());
    Force::Custom(forces, actuator);
    State s = system.realizeTopology();
    system.realizeModel(s);
    for (const ValveCase& v : valveCases()) {
        platen.setOneQ(s, 0, kX1);
        platen.setOneU(s, 0, kX2);
        actuator->setLoadPressure(s, v.pL);
        actuator->setCommand(s, kX1 + v.e);
        system.realize(s, Stage::Acceleration);
        EXPECT_FALSE(actuator->valveSaturated(s)) << v.name;
        EXPECT_NEAR(actuator->loadPressureRate(s), v.expected, 1e-12 * std::abs(v.expected)) << v.name;
    }
}

// ---------------------------------------------------------------- the test helper

TEST(Formulas, MaxAbsDiffComparesEqualLengthsOnly) {
    EXPECT_EQ(test::maxAbsDiff({1, 2, 3}, {1, 2.5, 2}), 1.0);
    // A shorter series is a failure, not a comparison of the overlap.
    EXPECT_NONFATAL_FAILURE(test::maxAbsDiff({1, 2, 3}, {1, 2}), "lengths 3 and 2");
}
