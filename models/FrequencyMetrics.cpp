#include "FrequencyMetrics.h"

#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Smallest n >= N whose prime factors are 2, 3 and 5: kissfft falls back
/// to an O(N^2) DFT on a large prime factor (20 s at 2048 Hz is 40961 =
/// 7 x 5851 samples: seconds instead of milliseconds).
size_t fastLength(size_t N) {
    for (size_t n = N;; ++n) {
        size_t m = n;
        for (size_t p : {2, 3, 5})
            while (m % p == 0) m /= p;
        if (m == 1) return n;
    }
}

/// Half spectrum (bins 0..n/2) of x zero-padded to n samples.
std::vector<std::complex<double>> halfSpectrum(std::vector<double> x, size_t n) {
    x.resize(n, 0.0);
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    std::vector<std::complex<double>> X;
    fft.fwd(X, x);
    return X;
}

}  // namespace

FrequencyEvaluation frequencyEvaluationIndex(const std::vector<double>& xm, const std::vector<double>& xd,
                                             double Ts, double fMin, double fMax) {
    if (xm.size() != xd.size() || xd.size() < 2)
        throw std::invalid_argument("FEI: signals must have equal length >= 2");
    // Zero padding to a fast FFT length keeps every sample; the index is a
    // ratio of cross- to auto-power sums over the bins, which padding only
    // samples more finely.
    const size_t n = fastLength(xd.size());
    const std::vector<std::complex<double>> Xm = halfSpectrum(xm, n), Xd = halfSpectrum(xd, n);
    const double df = 1.0 / (double(n) * Ts);  // bin spacing [Hz]
    std::complex<double> cross = 0;
    double power = 0, powerFreq = 0;
    for (size_t j = 1; j <= n / 2 && j < Xd.size(); ++j) {
        const double f = double(j) * df;
        if (f < fMin || f > fMax) continue;
        const double w = std::norm(Xd[j]);
        cross += Xm[j] * std::conj(Xd[j]);  // (X_m/X_d) |X_d|^2
        power += w;
        powerFreq += w * f;
    }
    if (!(power > 0)) throw std::invalid_argument("FEI: the desired signal has no content in the band");
    FrequencyEvaluation e;
    e.fei = cross / power;
    e.amplitude = std::abs(e.fei);
    const double phi = std::arg(e.fei);  // [rad]
    e.phaseDeg = phi * 180.0 / kPi;
    e.equivalentFrequency = powerFreq / power;
    e.delayMs = -phi / (2 * kPi * e.equivalentFrequency) * 1e3;
    return e;
}

double trackingIndicator(const std::vector<double>& xm, const std::vector<double>& xd) {
    if (xm.size() != xd.size()) throw std::invalid_argument("TI: signals must have equal length");
    double A = 0, TA = 0;
    for (size_t i = 0; i + 1 < xd.size(); ++i) {
        A += 0.5 * (xd[i + 1] + xd[i]) * (xm[i + 1] - xm[i]);
        TA += 0.5 * (xm[i + 1] + xm[i]) * (xd[i + 1] - xd[i]);
    }
    return 0.5 * (A - TA);
}

}  // namespace vrths
