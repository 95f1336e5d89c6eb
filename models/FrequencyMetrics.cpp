#include "FrequencyMetrics.h"

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <stdexcept>

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::complex<double>> halfSpectrum(const std::vector<double>& x) {
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    std::vector<std::complex<double>> X;
    fft.fwd(X, x);  // bins 0..N/2
    return X;
}

}  // namespace

FrequencyEvaluation frequencyEvaluationIndex(const std::vector<double>& xm, const std::vector<double>& xd,
                                             double Ts, double fMin, double fMax) {
    if (xm.size() != xd.size() || xd.size() < 2)
        throw std::invalid_argument("FEI: signals must have equal length >= 2");
    const std::vector<std::complex<double>> Xm = halfSpectrum(xm), Xd = halfSpectrum(xd);
    const double df = 1.0 / (double(xd.size()) * Ts);  // bin spacing [Hz]
    std::complex<double> cross = 0;
    double power = 0, powerFreq = 0;
    for (size_t j = 1; j <= xd.size() / 2 && j < Xd.size(); ++j) {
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
