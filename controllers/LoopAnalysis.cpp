#include "LoopAnalysis.h"

#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace vrths {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The injected command's amplitude [m]: a realistic small command, so that
// a law with limits inside it stays in its linear range.
constexpr double kAmplitude = 1e-3;

Measurement readingsOf(const SampledTablePlant& p, const Eigen::VectorXd& x, double t) {
    Measurement y;
    y.t = t;
    y.x_table = p.Cx.dot(x);
    y.a_table = p.Ca.dot(x);
    y.F_actuator = p.platenMass * y.a_table;
    return y;
}

double wrapDeg(double deg) {  // to (-180, 180]
    deg = std::fmod(deg + 180.0, 360.0);
    if (deg <= 0) deg += 360.0;
    return deg - 180.0;
}

// The unwrapped phase of L(f) nearest a neighbour's unwrapped phase [deg].
double phaseNear(std::complex<double> L, double neighbourDeg) {
    const double a = std::arg(L) * 180.0 / kPi;
    return a + 360.0 * std::round((neighbourDeg - a) / 360.0);
}

// Which odd multiple of -180 deg a phase is past: floor((phi + 180) / 360).
double branchOf(double phaseDeg) { return std::floor((phaseDeg + 180.0) / 360.0); }

}  // namespace

SampledTablePlant SampledTablePlant::ofEq5(const LinearModelParams& model, double Ts) {
    const DiscreteModel d = LinearTableModel(model).discretizeZoh(Ts);
    SampledTablePlant p;
    p.Phi = d.Phi;
    p.Gamma = d.Gamma;
    p.Cx = LinearTableModel::Cx();
    p.Ca = LinearTableModel::Ca();
    p.platenMass = model.platenMass;
    p.Ts = Ts;
    return p;
}

std::complex<double> loopGainAt(const ControllerMaker& make, const SampledTablePlant& plant, double f) {
    const double T = plant.Ts, w = 2 * kPi * f;
    const long n = long(plant.Phi.rows());
    // The plant starts in its steady state under u_in[k] = A cos(w k T):
    // x[k] = A Re(X e^{iwkT}), X = (e^{iwT} I - Phi)^-1 Gamma.
    const std::complex<double> z = std::polar(1.0, w * T);
    const Eigen::MatrixXcd M = z * Eigen::MatrixXcd::Identity(n, n) - plant.Phi.cast<std::complex<double>>();
    const Eigen::VectorXcd X = M.partialPivLu().solve(plant.Gamma.cast<std::complex<double>>());
    Eigen::VectorXd x = kAmplitude * X.real();

    const double period = 1.0 / (f * T);  // samples per period
    const long settle = std::lround(std::max(0.5 / T, 3 * period));
    const long measure = std::lround(std::max(0.5 / T, 4 * period));
    std::unique_ptr<Controller> c = make();
    // u_c[k] = a cos + b sin + c0 over the window, by least squares (exact
    // for a sinusoidal steady state whatever the number of periods).
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (long k = 0; k < settle + measure; ++k) {
        const double uc = c->update(0.0, readingsOf(plant, x, double(k) * T));
        const double uin = kAmplitude * std::cos(w * double(k) * T);
        x = plant.Phi * x + plant.Gamma * uin;
        if (k < settle) continue;
        const Eigen::Vector3d g(std::cos(w * double(k) * T), std::sin(w * double(k) * T), 1.0);
        N += g * g.transpose();
        r += g * uc;
    }
    const Eigen::Vector3d ab = N.ldlt().solve(r);
    // u_c = Re(U e^{iwkT}) = a cos - (-b) sin: U = a - i b.
    const std::complex<double> Uc(ab(0), -ab(1));
    return -Uc / kAmplitude;
}

LoopMargins loopMargins(const ControllerMaker& make, const SampledTablePlant& plant, double fLow,
                        int pointsPerDecade) {
    const double fHigh = 0.98 * 0.5 / plant.Ts;
    const int n = std::max(2, int(std::ceil(std::log10(fHigh / fLow) * pointsPerDecade)) + 1);
    std::vector<double> f(n), mag(n), phase(n);
    std::vector<std::complex<double>> L(n);
    for (int i = 0; i < n; ++i) {
        f[i] = fLow * std::pow(fHigh / fLow, double(i) / double(n - 1));
        L[i] = loopGainAt(make, plant, f[i]);
        mag[i] = std::abs(L[i]);
        phase[i] = i == 0 ? std::arg(L[i]) * 180.0 / kPi : phaseNear(L[i], phase[i - 1]);
    }
    LoopMargins m;
    m.gainDb = m.phaseDeg = m.delayMs = kInf;
    // Bisection on log f between f[i] and f[i+1] for the sign change of g.
    auto bisect = [&](int i, const std::function<double(std::complex<double>, double)>& g,
                      std::complex<double>& Lc, double& phc) {
        double lo = f[i], hi = f[i + 1], phLo = phase[i];
        const double gLo = g(L[i], phase[i]);
        for (int it = 0; it < 20; ++it) {
            const double mid = std::sqrt(lo * hi);
            const std::complex<double> Lm = loopGainAt(make, plant, mid);
            const double phm = phaseNear(Lm, phLo);
            if ((g(Lm, phm) > 0) == (gLo > 0)) {
                lo = mid;
                phLo = phm;
            } else {
                hi = mid;
            }
        }
        const double fc = std::sqrt(lo * hi);
        Lc = loopGainAt(make, plant, fc);
        phc = phaseNear(Lc, phLo);
        return fc;
    };
    for (int i = 0; i + 1 < n; ++i) {
        if ((mag[i] - 1.0) * (mag[i + 1] - 1.0) < 0) {
            std::complex<double> Lc;
            double phc = 0;
            const double fc = bisect(
                i, [](std::complex<double> l, double) { return std::abs(l) - 1.0; }, Lc, phc);
            const double pm = wrapDeg(phc + 180.0);
            if (pm < m.phaseDeg) {
                m.phaseDeg = pm;
                m.gainCrossoverHz = fc;
            }
            m.delayMs = std::min(m.delayMs, pm <= 0 ? 0.0 : 1e3 * (pm * kPi / 180.0) / (2 * kPi * fc));
        }
        if (branchOf(phase[i]) != branchOf(phase[i + 1])) {
            const double target = branchOf(std::max(phase[i], phase[i + 1]));  // the -180 - 360 n crossed
            std::complex<double> Lc;
            double phc = 0;
            const double fp = bisect(
                i, [target](std::complex<double>, double ph) { return ph + 180.0 - 360.0 * target; }, Lc,
                phc);
            const double gm = -20.0 * std::log10(std::abs(Lc));
            if (gm < m.gainDb) {
                m.gainDb = gm;
                m.phaseCrossoverHz = fp;
            }
        }
    }
    // The sensitivity peak: the grid's largest |S|, refined by golden section.
    int best = 0;
    for (int i = 1; i < n; ++i)
        if (std::abs(1.0 + L[i]) < std::abs(1.0 + L[best])) best = i;
    double lo = std::log(f[std::max(0, best - 1)]), hi = std::log(f[std::min(n - 1, best + 1)]);
    auto distance = [&](double lf) { return std::abs(1.0 + loopGainAt(make, plant, std::exp(lf))); };
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo), da = distance(a), db = distance(b);
    for (int it = 0; it < 20; ++it) {
        if (da < db) {
            hi = b;
            b = a;
            db = da;
            a = hi - phi * (hi - lo);
            da = distance(a);
        } else {
            lo = a;
            a = b;
            da = db;
            b = lo + phi * (hi - lo);
            db = distance(b);
        }
    }
    const double smallest = std::min({da, db, std::abs(1.0 + L[best])});
    m.sensitivityPeakDb = 0.0 - 20.0 * std::log10(smallest);  // 0.0 -: no "-0" for |S| = 1
    return m;
}

double commandNoiseRms(const ControllerMaker& make, const SampledTablePlant& plant,
                       const SensorParams& sensors) {
    if (!sensors.noise) return 0.0;
    const double T = plant.Ts;
    const double sigmas[3] = {sensors.displacementRms, sensors.accelerationRms, sensors.forceRms};
    const long minSamples = std::lround(1.0 / T), maxSamples = std::lround(30.0 / T);
    const long tail = std::lround(0.2 / T);
    double variance = 0;
    // sensors.noise_streams = shared: F's noise is x's scaled, one channel
    // whose impulse is on both readings at once.
    const bool shared = sensors.streams == NoiseStreams::Shared;
    for (int channel = 0; channel < 3; ++channel) {
        if (shared && channel == 2) continue;
        if (sigmas[channel] == 0 && !(shared && channel == 0)) continue;
        std::unique_ptr<Controller> c = make();
        Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.Phi.rows());
        double energy = 0, recent = 0;
        std::vector<double> u2;
        bool settled = false;
        for (long k = 0; k < maxSamples; ++k) {
            Measurement y = readingsOf(plant, x, double(k) * T);
            if (k == 0) {
                // The impulse is on the reading, not on the plant: F's noise
                // is the load cell's own, not the platen's inertia.
                if (channel == 0) y.x_table += sigmas[0];
                if (channel == 1) y.a_table += sigmas[1];
                if (channel == 2 || (shared && channel == 0)) y.F_actuator += sigmas[2];
            }
            const double u = c->update(0.0, y);
            if (!std::isfinite(u)) return kInf;
            x = plant.Phi * x + plant.Gamma * u;
            energy += u * u;
            u2.push_back(u * u);
            recent += u * u;
            if (long(u2.size()) > tail) recent -= u2[u2.size() - 1 - size_t(tail)];
            if (k + 1 >= minSamples && recent <= 1e-12 * energy) {
                settled = true;
                break;
            }
        }
        if (!settled) return kInf;
        variance += energy;
    }
    return std::sqrt(variance);
}

}  // namespace vrths
