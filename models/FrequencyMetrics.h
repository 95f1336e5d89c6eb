#pragma once
// Frequency-domain tracking metrics of docs/MODEL.md section 9.
//
// FEI (frequency-domain evaluation index, Guo et al.): with X_d, X_m the
// discrete Fourier transforms of the desired x_d and measured x_m,
//   FEI  = sum_j (X_m(f_j) / X_d(f_j)) w_j,   w_j = |X_d(f_j)|^2 / sum_j |X_d(f_j)|^2
//        = sum_j X_m(f_j) conj(X_d(f_j)) / sum_j |X_d(f_j)|^2
// (the second form is the same sum, safe where X_d = 0, whose weight is 0),
// over the positive frequencies f_j = j/(N T_s), j = 1..floor(N/2) (the DC
// bin is left out: a constant offset is not tracking), optionally limited to
// [fMin, fMax]. Amplitude A0 = |FEI|, phase phi = arg FEI [deg],
// equivalent frequency f_eq = sum_j |X_d|^2 f_j / sum_j |X_d|^2 [Hz],
// delay = -phi / (2 pi f_eq) [ms] (positive: x_m lags). The transforms use
// Eigen's FFT module (kissfft back end).
//
// TI (tracking indicator, Mercan & Ricles): the area enclosed in the
// (x_d, x_m) plane, by the trapezoidal rule,
//   A  = sum_i 1/2 (x_d,i+1 + x_d,i)(x_m,i+1 - x_m,i)
//   TA = sum_i 1/2 (x_m,i+1 + x_m,i)(x_d,i+1 - x_d,i)
//   TI = 1/2 (A - TA)   [m^2]; 0 for identical signals, > 0 when x_m lags.

#include <complex>
#include <limits>
#include <vector>

namespace vrths {

struct FrequencyEvaluation {
    std::complex<double> fei;        ///< the complex index [-]
    double amplitude = 0;            ///< A0 = |FEI| [-]
    double phaseDeg = 0;             ///< arg FEI [deg]
    double equivalentFrequency = 0;  ///< f_eq [Hz]
    double delayMs = 0;              ///< -phi/(2 pi f_eq) [ms]
};

/// FEI of x_m against x_d sampled at T_s [s]; throws std::invalid_argument
/// for empty or unequal signals or an x_d without content in the band.
FrequencyEvaluation frequencyEvaluationIndex(const std::vector<double>& xm, const std::vector<double>& xd,
                                             double Ts, double fMin = 0.0,
                                             double fMax = std::numeric_limits<double>::infinity());

/// TI of x_m against x_d [m^2]; throws std::invalid_argument for unequal sizes.
double trackingIndicator(const std::vector<double>& xm, const std::vector<double>& xd);

}  // namespace vrths
