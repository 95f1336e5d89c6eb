#pragma once
// Frequency-domain tracking metrics, defined in docs/MODEL.md section 9:
// FEI (frequency-domain evaluation index, Guo et al.) over the positive
// frequencies f_j = j/(N T_s) (no DC bin: a constant offset is not
// tracking), optionally limited to [fMin, fMax], by Eigen's FFT (kissfft);
// TI (tracking indicator, Mercan & Ricles) [m^2], the area enclosed in the
// (x_d, x_m) plane by the trapezoidal rule: 0 for identical signals, > 0
// when x_m lags.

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
